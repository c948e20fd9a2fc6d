// intentbody eval --model MODEL.safetensors --data DIR|builtin:MODE[:N] [--json] [--baseline]
// Runs every clip through the streaming estimator exactly as the layer does and prints MPJPE for
// the creator group vs the others, per motion class and per operator, MPJRE, jitter and foot
// sliding (inference/eval.h). --baseline evaluates the model's mean pose instead (its networks'
// output fixed at the training mean), the trivial reference a model must beat.
#include <cstdio>

#include "cli.h"
#include "inference/eval.h"
#include "inference/train_clips.h"
#include "inference/train_model.h"

namespace {

using namespace intentbody;

int run_eval(const cli::Args& args) {
    const std::string model_path = cli::option(args, "--model"), data = cli::option(args, "--data");
    if (model_path.empty() || data.empty()) {
        std::fprintf(stderr, "usage: intentbody eval --model MODEL.safetensors --data DIR|builtin:MODE[:N] [--json] "
                             "[--baseline]\n");
        return 2;
    }
    Model model = load_model(model_path);
    if (cli::flag(args, "--baseline")) model = mean_pose_model(model);
    const auto clips = load_clips(data);
    const EvalReport rep = evaluate(model, clips);
    if (cli::flag(args, "--json")) {
        std::printf("%s\n", report_json(rep).c_str());
    } else {
        std::printf("model %s%s, data %s (%zu clips)\n\n%s", model_path.c_str(),
                    cli::flag(args, "--baseline") ? " (mean-pose baseline)" : "", data.c_str(), clips.size(),
                    report_table(rep).c_str());
    }
    return 0;
}

INTENTBODY_COMMAND("eval", "evaluate a model on a dataset as the layer runs it", run_eval);

}  // namespace
