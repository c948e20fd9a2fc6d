// intentbody eval --model MODEL.safetensors --data DIR|builtin:MODE[:N[:SEED]] [--json] [--baseline]
// Runs every clip through the streaming estimator exactly as the layer does and prints MPJPE for
// the creator group vs the others, per motion class and per operator, MPJRE, jitter and foot
// sliding (evaluation/eval.h). --baseline evaluates the model's mean pose instead (its networks'
// output fixed at the training mean), the trivial reference a model must beat.
// The estimator's post-processing (EstimatorOptions, estimator/estimator.h) defaults to what the
// layer runs; --smoothing S, --head-follow SECONDS, --head-follow-horizontal, --no-hand-ik and
// --no-foot-lock change it, to tune it.
#include <cstdio>
#include <stdexcept>

#include "cli.h"
#include "evaluation/eval.h"
#include "training/train_clips.h"
#include "training/train_model.h"

namespace {

using namespace intentbody;

const char* kUsage =
    "usage: intentbody eval --model MODEL.safetensors --data DIR|builtin:MODE[:N[:SEED]] [--json] [--baseline]\n"
    "                       [--smoothing S] [--head-follow SECONDS] [--head-follow-horizontal] [--no-hand-ik]\n"
    "                       [--no-foot-lock]\n"
    "  Runs the streaming estimator on every clip as the layer does and prints MPJPE (creators vs\n"
    "  held-out operators, per class and operator), MPJRE, jitter and foot sliding (docs/metrics.md).\n"
    "  builtin:MODE[:N[:SEED]]: the built-in generator, N clips per class and operator (default 1), MODE\n"
    "  seated or direct (docs/training.md).\n"
    "  --baseline: the mean pose (the networks' outputs zeroed) with the same head and hand fitting.\n";

int run_eval(const cli::Args& args) {
    const std::string model_path = cli::option(args, "--model"), data = cli::option(args, "--data");
    if (model_path.empty() || data.empty()) return cli::usage_error(kUsage);
    EvalOptions eo;
    EstimatorOptions& est = eo.estimator;
    est.smoothing = float(cli::number_option(args, "--smoothing", est.smoothing, 0, 1));
    est.head_follow_s = float(cli::number_option(args, "--head-follow", est.head_follow_s, 0, 1e6));
    if (cli::flag(args, "--head-follow-horizontal")) est.head_follow_vertical = false;
    if (cli::flag(args, "--no-hand-ik")) est.hands_follow_controllers = false;
    if (cli::flag(args, "--no-foot-lock")) est.foot_lock = false;
    Model model = load_model(model_path);
    if (cli::flag(args, "--baseline")) model = mean_pose_model(model);
    const auto clips = load_clips(data);
    const EvalReport rep = evaluate(model, clips, eo);
    if (cli::flag(args, "--json")) {
        std::printf("%s\n", report_json(rep).c_str());
    } else {
        std::printf("model %s%s, data %s (%zu clips); smoothing %.2f, head follow %.2f s%s%s%s\n\n%s",
                    model_path.c_str(), cli::flag(args, "--baseline") ? " (mean-pose baseline)" : "", data.c_str(),
                    clips.size(), est.smoothing, est.head_follow_s,
                    est.head_follow_vertical ? "" : " (horizontal only)", est.hands_follow_controllers ? "" : ", no hand IK",
                    est.foot_lock ? "" : ", no foot lock",
                    report_table(rep).c_str());
    }
    return 0;
}

INTENTBODY_COMMAND("eval", "evaluate a model on a dataset as the layer runs it", kUsage, run_eval);

}  // namespace
