// intentbody adapt --model BASE.safetensors --data SESSION --out USER.adapt.safetensors
//                  [--config CONFIG.json] [--json]
// Adapts a model to one user from a session of their own data (training/adapt.h): the readouts
// refit on part of the session, checked on the rest, refused when they make it worse. The result
// is an adaptation file beside the base model (model_file.h); --config points the layer at it.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "estimator/model_file.h"
#include "evaluation/eval.h"
#include "motion/calibration.h"
#include "training/adapt.h"
#include "training/train_clips.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "adapt",
    .options = {
        cli::text("--model", "BASE.safetensors", "the model to adapt").needed(),
        cli::text("--data", "DIR|builtin:MODE[:N[:SEED[:OPS]]]",
                  "the user's session: their recordings and the targets they watched").needed(),
        cli::text("--out", "USER.adapt.safetensors", "the adaptation (not written when it is refused)").needed(),
        cli::text("--config", "CONFIG.json",
                  "set \"adaptation\" in that layer config file to --out (created when missing; other keys kept)"),
        cli::flag("--json", "print the result as a JSON object"),
    },
    .about =
        "  Refits the model's two readouts to one user's session (training/adapt.h) and writes them to an\n"
        "  adaptation file that the layer loads beside the model (config key \"adaptation\"; a running app\n"
        "  picks up a new one within a second). A quarter of the session's clips is kept back to check: an\n"
        "  adaptation that does not lower their MPJPE is refused (exit code 3, nothing written).\n",
};

int run_adapt(const cli::Parsed& args) {
    const std::string model_path = args.text("--model"), data = args.text("--data"), out = args.text("--out"),
                      config = args.text("--config");
    const Model base = load_model(model_path);
    const auto clips = load_clips(data);
    AdaptResult r = adapt_model(base, clips, [](const Model& m, const std::vector<DatasetClip>& c) {
        return evaluate(m, c).overall.mpjpe_cm;
    });
    const nlohmann::ordered_json about = {{"model", model_path},
                                          {"data", data},
                                          {"date", cli::utc_now()},
                                          {"method", "readouts refit (ridge towards the base)"},
                                          {"pose_lambda", r.pose_lambda},
                                          {"root_lambda", r.root_lambda},
                                          {"fit_clips", r.fit_clips},
                                          {"check_clips", r.check_clips},
                                          {"fit_frames", r.fit_frames},
                                          {"check_frames", r.check_frames},
                                          {"base_check_mpjpe_cm", r.base_check_mpjpe_cm},
                                          {"adapted_check_mpjpe_cm", r.adapted_check_mpjpe_cm},
                                          {"seconds", r.seconds}};
    if (r.accepted) {
        r.adaptation.about_json = about.dump();
        save_adaptation(out, r.adaptation);
        if (!config.empty())
            set_config_value(config, "adaptation", nlohmann::json(std::filesystem::absolute(out).string()).dump());
    }
    if (args.flag("--json")) {
        nlohmann::ordered_json j = about;
        j["accepted"] = r.accepted;
        j["out"] = r.accepted ? out : "";
        if (r.accepted && !config.empty()) j["config"] = config;
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("%s: fit on %d clips (%lld frames), checked on %d others (%lld frames): MPJPE %.2f -> %.2f cm (%.1f s)\n",
                    data.c_str(), r.fit_clips, r.fit_frames, r.check_clips, r.check_frames, r.base_check_mpjpe_cm,
                    r.adapted_check_mpjpe_cm, r.seconds);
        if (!r.accepted)
            std::printf("  refused: it does not make the clips it was not fit on better; nothing written\n");
        else
            std::printf("  wrote %s%s\n", out.c_str(), config.empty() ? "" : (" and set \"adaptation\" in " + config).c_str());
    }
    return r.accepted ? 0 : 3;
}

INTENTBODY_COMMAND("adapt a model to one user from a session of their own data", kSpec, run_adapt);

}  // namespace
