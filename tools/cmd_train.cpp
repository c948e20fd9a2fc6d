// intentbody train --data DIR|builtin:MODE[:N[:SEED[:OPS]]] [--config train.json] --out MODEL.safetensors
//                  [--start MODEL.safetensors] [--checkpoint FILE | --no-checkpoint] [--quiet]
// Trains the pose network (operator features -> target joint rotations) and the root network
// (target rotations -> target root steps), see training/train_model.h and docs/training.md.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.h"
#include "estimator/model_file.h"
#include "estimator/text_util.h"
#include "training/train_clips.h"
#include "training/train_model.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "train",
    .options = {
        cli::text("--data", "DIR|builtin:MODE[:N[:SEED[:OPS]]]", "a dataset folder, or the built-in generator").needed(),
        cli::text("--out", "MODEL.safetensors", "the trained model").needed(),
        cli::text("--config", "train.json", "the training settings").otherwise("every field's default"),
        cli::text("--start", "MODEL.safetensors", "fine-tune: start from this model's networks (same kind and shape)")
            .otherwise("a fresh initialisation"),
        cli::text("--checkpoint", "FILE", "resumable state; a matching one is resumed").otherwise("MODEL.safetensors.ckpt"),
        cli::flag("--no-checkpoint", "no checkpoint"),
        cli::flag("--quiet", "progress only when a validation runs"),
    },
    .about =
        "  Trains the pose network (operator features -> joint rotations) and the root network (rotations ->\n"
        "  root translation) on a dataset; the config's fields and defaults are in docs/training.md.\n",
};

std::string duration(double s) {
    char buf[32];
    const int m = int(s) / 60, sec = int(s) % 60;
    std::snprintf(buf, sizeof buf, "%dm%02ds", m, sec);
    return buf;
}

int run_train(const cli::Parsed& args) {
    const std::string data = args.text("--data"), out = args.text("--out");
    const std::string config_path = args.text("--config");
    TrainConfig cfg = config_path.empty() ? TrainConfig{} : TrainConfig::from_json(read_file(config_path, "a training config (JSON)"), config_path);
    const std::string ckpt = args.flag("--no-checkpoint") ? ""
                             : args.given("--checkpoint") ? args.text("--checkpoint")
                                                          : out + ".ckpt";
    const bool quiet = args.flag("--quiet");

    std::optional<Model> start;
    if (args.given("--start")) start = load_model(args.text("--start"));
    const auto clips = load_clips(data);
    std::fprintf(stderr, "train: %zu clips from %s; config %s\n", clips.size(), data.c_str(), cfg.to_json().c_str());
    std::string command = "intentbody train";
    for (const auto& a : args.args()) command += " " + a;
    nlohmann::json prov = {{"command", command},
                           {"data", data},
                           {"dataset_clips", clips.size()},
                           {"config_file", config_path},
                           {"seed", cfg.seed},
                           {"date", cli::utc_now()},
                           {"trainer", "intentbody LstmTrainer (truncated BPTT, Adam)"}};
    if (start) {  // and how the start model was made, so that a chain of fine-tunings can be traced
        prov["start_model"] = args.text("--start");
        prov["start_model_provenance"] = nlohmann::json::parse(start->meta.provenance_json, nullptr, false);
    }
    auto progress = [&](const TrainProgress& p) {
        if (quiet && p.validation_loss < 0) return;
        const int width = 24, filled = int(double(width) * p.iteration / std::max(1, p.iterations));
        std::string bar(size_t(filled), '#');
        bar.resize(size_t(width), '.');
        char val[32] = "";
        if (p.validation_loss >= 0) std::snprintf(val, sizeof val, " val %.4f", p.validation_loss);
        std::fprintf(stderr, "[%s] %s %6d/%d loss %.4f%s %7.0f frames/s ETA %s\n", p.network, bar.c_str(), p.iteration,
                     p.iterations, p.train_loss, val, p.frames_per_s, duration(p.eta_s).c_str());
    };
    TrainResult r = train_model(clips, cfg, ckpt, prov.dump(), progress, start ? &*start : nullptr);
    save_model(out, r.model);
    auto loss = [](double v) {  // no validation ran (0 iterations, or no validation clips): say so
        return v >= 1e300 ? std::string("-") : strprintf("%.4f", v);
    };
    std::printf("trained %s in %s: %d training clips (%lld frames), %d validation clips (%lld frames); "
                "best validation loss pose %s, root %s\n",
                out.c_str(), duration(r.seconds).c_str(), r.training_clips, r.training_frames, r.validation_clips,
                r.validation_frames, loss(r.pose_validation_loss).c_str(), loss(r.root_validation_loss).c_str());
    return 0;
}

INTENTBODY_COMMAND("train the pose and root networks on a dataset", kSpec, run_train);

}  // namespace
