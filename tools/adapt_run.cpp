#include "adapt_run.h"

#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "estimator/model_file.h"
#include "evaluation/eval.h"
#include "motion/calibration.h"
#include "training/adapt.h"

namespace intentbody::cli {

AdaptRun adapt_and_save(const std::string& model_path, const Model& base, const std::vector<DatasetClip>& session,
                        const std::string& data, const std::string& out, const std::string& config,
                        const AdaptOptions& options) {
    AdaptResult r = adapt_model(
        base, session, [](const Model& m, const std::vector<DatasetClip>& c) { return evaluate(m, c).overall.mpjpe_cm; },
        options);
    AdaptRun run;
    run.accepted = r.accepted;
    run.report = {{"model", model_path},
                  {"data", data},
                  {"date", utc_now()},
                  {"method", adapt_fit_info(r.fitted).method},
                  {"fit", adapt_fit_info(r.fitted).name},
                  {"pose_lambda", r.pose_lambda},
                  {"root_lambda", r.root_lambda},
                  {"fit_clips", r.fit_clips},
                  {"check_clips", r.check_clips},
                  {"fit_frames", r.fit_frames},
                  {"check_frames", r.check_frames},
                  {"base_check_mpjpe_cm", r.base_check_mpjpe_cm},
                  {"adapted_check_mpjpe_cm", r.adapted_check_mpjpe_cm},
                  {"seconds", r.seconds}};
    if (!r.input_gain.empty()) {
        run.report["adapter_steps"] = options.input_iterations;
        run.report["input_gain"] = r.input_gain;
        run.report["input_offset"] = r.input_offset;
        run.report["input_fit_mse"] = {r.input_fit_mse_before, r.input_fit_mse_after};
    }
    if (r.user_delay_s >= 0) run.report["user_delay_s"] = r.user_delay_s;
    if (r.accepted) {
        r.adaptation.about_json = run.report.dump();
        save_adaptation(out, r.adaptation);
        if (!config.empty())
            set_config_value(config, "adaptation", nlohmann::json(std::filesystem::absolute(out).string()).dump());
    }
    run.report["accepted"] = r.accepted;
    run.report["out"] = r.accepted ? out : "";
    if (r.accepted && !config.empty()) run.report["config"] = config;
    return run;
}

void print_adapt_run(const AdaptRun& run) {
    const auto& j = run.report;
    std::printf("%s: fit on %d clips (%lld frames), checked on %d others (%lld frames): MPJPE %.2f -> %.2f cm (%.1f s)\n",
                j["data"].get<std::string>().c_str(), j["fit_clips"].get<int>(), j["fit_frames"].get<long long>(),
                j["check_clips"].get<int>(), j["check_frames"].get<long long>(), j["base_check_mpjpe_cm"].get<double>(),
                j["adapted_check_mpjpe_cm"].get<double>(), j["seconds"].get<double>());
    if (j.contains("user_delay_s"))
        std::printf("  the user's reaction delay: %.2f s (their clips scored on their own clock)\n", j["user_delay_s"].get<double>());
    if (!run.accepted)
        std::printf("  refused: it does not make the clips it was not fit on better; nothing written\n");
    else
        std::printf("  wrote %s%s\n", j["out"].get<std::string>().c_str(),
                    j.contains("config") ? (" and set \"adaptation\" in " + j["config"].get<std::string>()).c_str() : "");
}

}  // namespace intentbody::cli
