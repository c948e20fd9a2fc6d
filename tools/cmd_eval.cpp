// intentbody eval --model MODEL.safetensors --data DIR|builtin:MODE[:N[:SEED[:OPS]]] [--json] [--baseline mean|ik]
// Runs every clip through the streaming estimator exactly as the layer does and prints MPJPE for
// the creator group vs the others, per motion class and per operator, MPJRE, jitter and foot
// sliding, still-stance foot drift and lift (evaluation/eval.h). --baseline mean evaluates the
// model's mean pose instead (its networks' output fixed at the training mean), the trivial
// reference a model must beat; --baseline ik the IK peer (estimator/ik_body.h, as VR IK rigs
// build a body), the reference a standing-direct model must beat.
// The estimator's post-processing (EstimatorOptions, estimator/estimator.h) defaults to what the
// layer runs; --smoothing S, --head-follow SECONDS, --head-follow-horizontal, --no-hand-ik,
// --no-foot-lock, --no-still-feet and --still-body change it, to tune it; --weights the networks' weight storage
// (what the layer config's "weights" picks); --adaptation FILE adds a user's adaptation (intentbody adapt).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cli.h"
#include "sheet_svg.h"
#include "view_page.h"
#include "estimator/model_file.h"
#include "estimator/text_util.h"
#include "evaluation/eval.h"
#include "training/train_clips.h"
#include "training/train_model.h"

namespace {

using namespace intentbody;

const EstimatorOptions kLayerDefaults;  // what the layer runs

const cli::Spec kSpec{
    .name = "eval",
    .options = {
        cli::text("--model", "MODEL.safetensors", "the model").needed(),
        cli::text("--data", "DIR|builtin:MODE[:N[:SEED[:OPS]]]", "a dataset folder, or the built-in generator").needed(),
        cli::flag("--json", "print the report as JSON"),
        cli::choice("--baseline", {"mean", "ik"},
                    "mean: the mean pose (the networks' outputs zeroed) with the same head and hand fitting; ik: the IK peer"),
        cli::text("--smoothing", "auto|S",
                  strprintf("One-Euro smoothing of the output body, 0 = off, up to 1; auto: the mode's own, as the layer's\n"
                            "default (%.2f seated intent, %.2f standing direct)",
                            double(kSeatedSmoothing), double(kStandingSmoothing)))
            .fallback("auto"),
        cli::number("--head-follow", "SECONDS", 0, 1e6, "time constant of the body following the head, 0 = at once")
            .fallback(kLayerDefaults.head_follow_s),
        cli::flag("--head-follow-horizontal", "the body follows the head horizontally only"),
        cli::flag("--no-hand-ik", "the hands do not follow the controllers"),
        cli::number("--elbow-from-hand", "SHARE", 0, 1,
                    "standing direct: how far the elbow's side turns from the network's towards the one the\n"
                    "controller's orientation implies (0 = the network's)")
            .fallback(kLayerDefaults.elbow_from_hand),
        cli::flag("--no-foot-lock", "no foot locking"),
        cli::flag("--no-still-feet", "standing direct: the network's legs even while the user stands still"),
        cli::number("--still-body", "SHARE", 0, 1, "standing direct: how far a still user's pelvis and legs move toward the IK peer's")
            .fallback(kLayerDefaults.still_body),
        cli::text("--user-height", "auto|M",
                  "the user's height the estimator is given: M metres for every clip, or auto (the layer's\n"
                  "default 1.70 m until measured from the headset while standing); default: each clip's\n"
                  "true height (a calibrated user)"),
        cli::number("--height-off", "PERCENT", -30, 30,
                    "the user height the estimator is given is off the true one by PERCENT (an uncalibrated user)")
            .fallback(0),
        cli::text("--adaptation", "USER.adapt.safetensors", "a user's adaptation of the model (intentbody adapt)"),
        cli::text("--save", "DIR", "a replay per clip, DIR/CLIP.json: the estimate beside the truth (intentbody view --open)"),
        cli::choice("--weights", {"fp32", "bf16", "int8"}, "the networks' weight storage (default int8, as the layer's)"),
        cli::choice("--target-clock", {"target", "operator"},
                    "operator: seated clips of simulated operators are scored against the target on the\n"
                    "operator's clock (their reaction delay and tempo taken out; docs/metrics.md)"),
    },
    .about =
        "  Runs the streaming estimator on every clip as the layer does and prints MPJPE (creators vs\n"
        "  held-out operators, per class and operator), MPJRE, jitter and foot sliding (docs/metrics.md).\n"
        "  builtin:MODE[:N[:SEED[:OPS]]]: the built-in generator, N clips per class and operator (default 1), MODE\n"
        "  seated, direct or still (the still-stance set), OPS the operators (default all: C1-C3, H1-H6; wide,\n"
        "  strategy, unseen: operators unlike the creators, docs/operator-model.md); still:SPEC = SPEC's arms over a still stance\n"
        "  (the person's own, from the clip's stillest standing frame; clips without one are left out;\n"
        "  docs/training.md). The post-processing options default to what the layer runs.\n",
};

// DIR/CLIP.json: the clip's scored frames as a replay (tools/view_page.h): the estimate, the
// truth, the tracked points at each frame's time, the error.
void save_replay(const std::string& dir, const Model& model, const DatasetClip& clip, const ClipEval& e) {
    view::Replay r;
    r.title = "IntentBody eval: " + clip.name + " (operator " + clip.operator_id + ", " + clip.label + ")";
    r.fps = model.meta.frame_rate_hz;
    r.names = model.skeleton.names;
    r.parents = model.skeleton.parents;
    r.tracks.push_back({"estimate", "#4aa3ff", e.estimate.positions});
    r.tracks.push_back({"truth", "#c8ccd4", e.truth.positions});
    for (double t : e.times) {
        const TrackingSample* s = sheet::sample_near(clip.input.samples, t, 1.0);
        r.markers.push_back(s ? *s : TrackingSample{});
    }
    r.compute_errors();
    std::string file = clip.name;
    for (char& c : file)
        if (c == '/' || c == '\\' || c == ':') c = '_';
    const std::string path = dir + "/" + file + ".json";
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << view::to_json(r);
    if (!f) throw std::runtime_error(path + ": cannot be written");
}

int run_eval(const cli::Parsed& args) {
    const std::string model_path = args.text("--model"), data = args.text("--data");
    EvalOptions eo;
    EstimatorOptions& est = eo.estimator;
    if (const std::string sm = args.text("--smoothing"); sm != "auto") est.smoothing = float(cli::parse_number(sm, "--smoothing", 0.0, 1.0));
    est.head_follow_s = float(args.number("--head-follow"));
    if (args.flag("--head-follow-horizontal")) est.head_follow_vertical = false;
    if (args.flag("--no-hand-ik")) est.hands_follow_controllers = false;
    est.elbow_from_hand = float(args.number("--elbow-from-hand"));
    if (args.flag("--no-foot-lock")) est.foot_lock = false;
    if (args.flag("--no-still-feet")) est.still_feet = false;
    est.still_body = float(args.number("--still-body"));
    eo.height_factor = float(1.0 + args.number("--height-off") / 100.0);
    if (const std::string h = args.text("--user-height"); !h.empty()) {
        eo.scale_to_target = false;
        est.auto_height = h == "auto";
        est.user_height_m = est.auto_height ? kDefaultUserHeightM : float(cli::parse_number(h, "--user-height", 0.5, 3.0));
    }
    if (!args.text("--weights").empty()) parse_storage(args.text("--weights"), &est.storage);
    const std::string baseline = args.text("--baseline");
    eo.ik_peer = baseline == "ik";
    Model model = load_model(model_path);
    if (const std::string a = args.text("--adaptation"); !a.empty()) apply_adaptation(load_adaptation(a, AdaptationBase(model)), &model);
    if (baseline == "mean") model = mean_pose_model(model);
    auto clips = load_clips(data);
    if (args.text("--target-clock") == "operator")
        for (DatasetClip& c : clips) put_on_operator_clock(&c);
    if (const std::string dir = args.text("--save"); !dir.empty()) {
        std::filesystem::create_directories(dir);
        eo.keep_sequences = true;
        eo.on_clip = [dir, &model](const DatasetClip& clip, const ClipEval& e) { save_replay(dir, model, clip, e); };
    }
    const EvalReport rep = evaluate(model, clips, eo);
    if (args.flag("--json")) {
        std::printf("%s\n", report_json(rep).c_str());
    } else {
        const std::string smoothing = est.smoothing >= 0.f ? strprintf("%.2f", est.smoothing)
                                                           : strprintf("auto (%.2f seated, %.2f standing)", kSeatedSmoothing, kStandingSmoothing);
        std::printf("model %s%s, data %s (%zu clips); %s weights, smoothing %s, head follow %.2f s%s%s%s%s%s\n\n%s",
                    model_path.c_str(),
                    baseline == "mean" ? " (mean-pose baseline)" : eo.ik_peer ? " (IK peer instead)" : "", data.c_str(),
                    clips.size(), storage_name(est.storage), smoothing.c_str(), est.head_follow_s,
                    est.head_follow_vertical ? "" : " (horizontal only)", est.hands_follow_controllers ? "" : ", no hand IK",
                    est.foot_lock ? "" : ", no foot lock", est.still_feet ? "" : ", no still feet",
                    !eo.scale_to_target ? strprintf(", user height %.2f m%s", est.user_height_m, est.auto_height ? " then measured" : "").c_str()
                    : eo.height_factor == 1.f ? "" : strprintf(", user height off by %+.1f %%", args.number("--height-off")).c_str(),
                    report_table(rep).c_str());
    }
    return 0;
}

INTENTBODY_COMMAND("evaluate a model on a dataset as the layer runs it", kSpec, run_eval);

}  // namespace
