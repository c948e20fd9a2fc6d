// `intentbody synth`: a dataset from target motions (the mocap folder and/or the built-in
// parametric motions) performed by simulated operators, in direct and/or seated-intent mode
// (motion/synth_dataset.h makes it; this file reads the options and prints the summary).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "motion/operator_sim.h"
#include "motion/synth_dataset.h"

namespace {
namespace fs = std::filesystem;
using namespace intentbody;

const SynthOptions kDefaults;

const cli::Spec kSpec{
    .name = "synth",
    .options = {
        cli::text("--out", "DIR", "the dataset folder"),
        cli::text("--mocap", "DIR", "BVH folder, searched recursively; 'none' to skip")
            .fallback(INTENTBODY_SOURCE_DIR "/../shared/data/mocap"),
        cli::integer("--builtin", "N", 0, 1000, "built-in clips per motion class per operator and mode; 0 to skip").fallback(kDefaults.builtin),
        cli::choice("--classes", {"paper", "all"}, "the 11 classes of the paper, or all (adds step_left/step_right)")
            .fallback("paper"),
        cli::choice("--mode", {"direct", "seated", "both"}, "operator mode").fallback("both"),
        cli::text("--operators", "LIST",
                  "all (C1-C3, H1-H6), creator, heldout, wide (W1-W6), strategy (S1-S3), unseen (W, S),\n"
                  "or ids and ranges: C1-C24,H2,W3 (C4-C64: more creators, drawn as C1-C3 are)")
            .fallback("all"),
        cli::number("--fps", "F", 1, 1000, "target frame rate").fallback(kDefaults.fps),
        cli::number("--rate", "HZ", 1, 2000, "tracking rate").fallback(kDefaults.rate_hz),
        cli::number("--segment", "S", 0.1, 1e5, "cut mocap clips into pieces of at most S seconds").fallback(kDefaults.segment_s),
        cli::integer("--augment", "N", 0, 100, "augmented variants per mocap piece: mirror, tempo, body size, heading")
            .fallback(kDefaults.augment),
        cli::integer("--splices", "N", 0, 100000, "extra targets spliced from two random pieces").fallback(kDefaults.splices),
        cli::integer("--arm-swaps", "N", 0, 100, "extra targets per mocap piece: its body with the arms of another\n"
                                                 "random piece (named armswap_BODY+ARMS_K)").fallback(kDefaults.arm_swaps),
        cli::number("--in-place", "M", 0, 100, "only mocap pieces whose hips stay within M m of their start and\n"
                                               "above 35% of standing hips height (no walking, lying, crawling); 0: all")
            .fallback(kDefaults.in_place_m),
        cli::number("--latency-ms", "MS", 0, 1000, "every operator's tracking latency; 0 = poses as an OpenXR runtime\n"
                                                   "predicts them for the requested time")
            .otherwise("each its own, 10-30 ms"),
        cli::integer("--seed", "N", 0, 4294967295LL, "random seed").fallback(kDefaults.seed),
        cli::flag("--list-operators", "print the simulated operators and stop"),
    },
    .about = "  A dataset of target motions (mocap and/or built-in) performed by simulated operators.\n",
    .forms = {"synth --out DIR [options]", "synth --list-operators"},
};

void print_operators() {
    std::printf("%-4s %-8s %6s %5s %6s %6s %5s %6s %5s %6s %6s %6s %5s %6s %5s\n", "id", "group", "height", "seat",
                "torso", "limit", "head", "travel", "arm", "hands", "lean", "delay", "tempo", "lat ms", "ride");
    for (const auto* list : {&default_operators(), &unseen_operators()})
        for (const auto& o : *list)
            std::printf("%-4s %-8s %6.2f %5.2f %6.2f %6.1f %5.2f %6.2f %5.2f %6.2f %6.2f %6.2f %5.2f %6.1f %5.2f\n",
                        o.id.c_str(), o.group.c_str(), o.height_m, o.seat_height_m, o.torso_gain,
                        o.torso_limit_rad * 57.2958f, o.head_gain, o.head_travel_m, o.arm_gain, o.hands_follow_body,
                        o.lean_follow_body, o.reaction_delay_s, o.tempo, o.latency_s * 1000.f, o.hands_ride_torso);
    std::printf("C4-C%d: more creators, drawn from C1-C3's ranges (seed 1000+i)\n", kMaxCreators);
}

int run_synth(const cli::Parsed& args) {
    if (args.flag("--list-operators")) return print_operators(), 0;
    if (!args.given("--out")) cli::usage_error("expected --out DIR");
    const std::string out = args.text("--out"), mocap = args.text("--mocap"), mode = args.text("--mode");
    const auto t_start = std::chrono::steady_clock::now();
    SynthOptions opt;
    opt.mocap_dir = mocap == "none" ? "" : mocap;
    opt.builtin = int(args.integer("--builtin"));
    opt.classes = args.text("--classes") == "all" ? all_motion_classes() : paper_motion_classes();
    opt.modes.clear();
    if (mode == "direct" || mode == "both") opt.modes.push_back(OperatorMode::kDirect);
    if (mode == "seated" || mode == "both") opt.modes.push_back(OperatorMode::kSeated);
    opt.operators.clear();
    for (const OperatorStyle* o : operators_named(args.text("--operators"), "--operators")) opt.operators.push_back(*o);
    if (args.given("--latency-ms"))
        for (OperatorStyle& o : opt.operators) o.latency_s = float(args.number("--latency-ms") / 1000.0);
    opt.fps = args.number("--fps");
    opt.rate_hz = args.number("--rate");
    opt.segment_s = args.number("--segment");
    opt.augment = int(args.integer("--augment"));
    opt.splices = int(args.integer("--splices"));
    opt.arm_swaps = int(args.integer("--arm-swaps"));
    opt.in_place_m = args.number("--in-place");
    opt.seed = unsigned(args.integer("--seed"));
    opt.note = [](const std::string& note) { std::fprintf(stderr, "synth: skip %s\n", note.c_str()); };
    if (!opt.mocap_dir.empty() && !fs::is_directory(opt.mocap_dir))
        throw std::runtime_error(mocap + ": not a directory (use --mocap none to skip)");
    if (opt.mocap_dir.empty() && opt.builtin == 0)
        throw std::runtime_error("no target motions: --mocap none and --builtin 0; expected at least one");

    const SynthReport r = make_synth_dataset(out, opt);
    uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(out))
        if (e.is_regular_file()) bytes += e.file_size();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("synth: %s\n", out.c_str());
    std::printf("  mocap: %d files (%d duplicate takes skipped), %.1f min -> %zu targets incl. augmented and spliced\n",
                r.mocap_files, r.duplicate_takes, r.mocap_seconds / 60, r.mocap_targets);
    if (r.not_in_place) std::printf("  not in place: %d pieces left out (--in-place %g)\n", r.not_in_place, opt.in_place_m);
    if (r.arm_swap_targets) std::printf("  arm swaps: %zu targets\n", r.arm_swap_targets);
    std::printf("  built-in: %zu targets (%zu classes x %d)\n", r.builtin_targets, opt.classes.size(), opt.builtin);
    std::printf("  targets: %zu, %.1f min; clips: %zu (", r.targets, r.target_seconds / 60, r.clips);
    for (const auto& [m, n] : r.clips_per_mode) std::printf(" %s %d", m.c_str(), n);
    std::printf(" ), %.1f min of operator input, %zu operators; %.1f MB; %.1f s\n", r.input_seconds / 60,
                opt.operators.size(), bytes / 1e6, secs);
    return 0;
}
INTENTBODY_COMMAND("make a dataset from target motions and simulated operators", kSpec, run_synth);
}  // namespace
