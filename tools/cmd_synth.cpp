// `intentbody synth`: a dataset from target motions (the mocap folder and/or the built-in
// parametric motions) performed by simulated operators, in direct and/or seated-intent mode.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "cli.h"
#include "motion/bvh.h"
#include "motion/dataset.h"
#include "motion/motion_library.h"
#include "motion/operator_sim.h"
#include "motion/retarget.h"
#include "estimator/rotation.h"
#include "estimator/text_util.h"

namespace {
namespace fs = std::filesystem;
using namespace intentbody;

const cli::Spec kSpec{
    .name = "synth",
    .options = {
        cli::text("--out", "DIR", "the dataset folder"),
        cli::text("--mocap", "DIR", "BVH folder, searched recursively; 'none' to skip")
            .fallback(INTENTBODY_SOURCE_DIR "/../shared/data/mocap"),
        cli::integer("--builtin", "N", 0, 1000, "built-in clips per motion class per operator and mode; 0 to skip").fallback(3),
        cli::choice("--classes", {"paper", "all"}, "the 11 classes of the paper, or all (adds step_left/step_right)")
            .fallback("paper"),
        cli::choice("--mode", {"direct", "seated", "both"}, "operator mode").fallback("both"),
        cli::text("--operators", "LIST", "all, creator, heldout, or ids: C1,C2,H1").fallback("all"),
        cli::number("--fps", "F", 1, 1000, "target frame rate").fallback(30),
        cli::number("--rate", "HZ", 1, 2000, "tracking rate").fallback(72),
        cli::number("--segment", "S", 0.1, 1e5, "cut mocap clips into pieces of at most S seconds").fallback(10),
        cli::integer("--augment", "N", 0, 100, "augmented variants per mocap piece: mirror, tempo, body size, heading")
            .fallback(1),
        cli::integer("--splices", "N", 0, 100000, "extra targets spliced from two random pieces").fallback(4),
        cli::integer("--arm-swaps", "N", 0, 100, "extra targets per mocap piece: its body with the arms of another\n"
                                                 "random piece (named armswap_BODY+ARMS_K)").fallback(0),
        cli::number("--latency-ms", "MS", 0, 1000, "every operator's tracking latency; 0 = poses as an OpenXR runtime\n"
                                                   "predicts them for the requested time")
            .otherwise("each its own, 10-30 ms"),
        cli::integer("--seed", "N", 0, 4294967295LL, "random seed").fallback(1),
        cli::flag("--list-operators", "print the simulated operators and stop"),
    },
    .about = "  A dataset of target motions (mocap and/or built-in) performed by simulated operators.\n",
    .forms = {"synth --out DIR [options]", "synth --list-operators"},
};

std::vector<const OperatorStyle*> pick_operators(const std::string& spec) {
    std::vector<const OperatorStyle*> out;
    for (const auto& o : default_operators())
        if (spec == "all" || spec == o.group) out.push_back(&o);
    if (!out.empty()) return out;
    size_t start = 0;
    while (start <= spec.size()) {
        const size_t end = std::min(spec.find(',', start), spec.size());
        const std::string id = spec.substr(start, end - start);
        const OperatorStyle* o = find_operator(id);
        if (!o) throw std::runtime_error("--operators: unknown operator '" + id + "' (known: C1-C3, H1-H6, all, creator, heldout)");
        out.push_back(o);
        start = end + 1;
    }
    return out;
}

// "13_29" from cmu_mb/13/CMU_13_29.bvh, "2_4" from cmu_cc3/002/002_04.bvh: the same take in two
// folders is used once.
std::string take_id(const fs::path& p) {
    std::string s = p.stem().string();
    if (s.rfind("CMU_", 0) == 0) s = s.substr(4);
    const size_t u = s.find('_');
    if (u == std::string::npos) return s;
    auto strip = [](std::string x) {
        x.erase(0, std::min(x.find_first_not_of('0'), x.size() - 1));
        return x;
    };
    return strip(s.substr(0, u)) + "_" + strip(s.substr(u + 1));
}

std::string safe(std::string s) {
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.')) c = '_';
    return s;
}

struct Target {
    std::string name, label;
    MotionClip clip;
};

void print_operators() {
    std::printf("%-4s %-8s %6s %5s %6s %6s %5s %6s %5s %6s %6s %6s %5s %6s\n", "id", "group", "height", "seat", "torso",
                "limit", "head", "travel", "arm", "hands", "lean", "delay", "tempo", "lat ms");
    for (const auto& o : default_operators())
        std::printf("%-4s %-8s %6.2f %5.2f %6.2f %6.1f %5.2f %6.2f %5.2f %6.2f %6.2f %6.2f %5.2f %6.1f\n", o.id.c_str(),
                    o.group.c_str(), o.height_m, o.seat_height_m, o.torso_gain, o.torso_limit_rad * 57.2958f, o.head_gain,
                    o.head_travel_m, o.arm_gain, o.hands_follow_body, o.lean_follow_body, o.reaction_delay_s, o.tempo,
                    o.latency_s * 1000.f);
}

int run_synth(const cli::Parsed& args) {
    if (args.flag("--list-operators")) return print_operators(), 0;
    if (!args.given("--out")) cli::usage_error("expected --out DIR");
    const std::string out = args.text("--out");
    const auto t_start = std::chrono::steady_clock::now();
    const std::string mocap = args.text("--mocap");
    const int builtin = int(args.integer("--builtin"));
    const std::string mode_s = args.text("--mode");
    const double fps = args.number("--fps");
    const double rate = args.number("--rate");
    const double segment = args.number("--segment");
    const int augment = int(args.integer("--augment"));
    const int splices = int(args.integer("--splices"));
    const int arm_swaps = int(args.integer("--arm-swaps"));
    const unsigned seed = unsigned(args.integer("--seed"));
    std::vector<OperatorStyle> styles;
    for (const OperatorStyle* o : pick_operators(args.text("--operators"))) styles.push_back(*o);
    if (args.given("--latency-ms")) {
        const double ms = args.number("--latency-ms");
        for (OperatorStyle& o : styles) o.latency_s = float(ms / 1000.0);
    }
    std::vector<OperatorMode> modes;
    if (mode_s == "direct" || mode_s == "both") modes.push_back(OperatorMode::kDirect);
    if (mode_s == "seated" || mode_s == "both") modes.push_back(OperatorMode::kSeated);
    const std::string classes = args.text("--classes");
    std::mt19937 rng(seed);

    // Targets shared by every operator and mode (one BVH each).
    std::vector<Target> targets, swapped;
    double mocap_seconds = 0;
    int mocap_files = 0, skipped = 0;
    if (mocap != "none") {
        if (!fs::is_directory(mocap)) throw std::runtime_error(mocap + ": not a directory (use --mocap none to skip)");
        std::vector<fs::path> files;
        for (const auto& e : fs::recursive_directory_iterator(mocap))
            if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        std::set<std::string> seen;
        std::vector<Target> pieces;
        for (const auto& f : files) {
            if (!seen.insert(take_id(f)).second) {
                ++skipped;
                continue;
            }
            const Bvh bvh = read_bvh(f.string());
            const JointMap* map = detect_joint_map(bvh);
            if (!map) {
                std::fprintf(stderr, "synth: skip %s: no built-in rig fits\n", f.string().c_str());
                continue;
            }
            const MotionClip clip = resampled(retarget(bvh, *map), fps);
            ++mocap_files;
            mocap_seconds += clip.duration();
            const int per = std::max(2, int(segment * fps));
            for (int first = 0, k = 0; first + int(fps) < clip.num_frames(); first += per, ++k) {
                Target t{safe(fs::relative(f, mocap).replace_extension().string()) + "_s" + std::to_string(k), "mocap",
                         sub_clip(clip, first, per + 1)};
                // Each piece starts above the origin facing -Z, like the built-in motions.
                t.clip = heading_rotated(t.clip, -heading_of(t.clip.frame_rotations(0)[0]));
                const Eigen::Vector3f shift(-t.clip.root[0].x(), 0.f, -t.clip.root[0].z());
                for (auto& r : t.clip.root) r += shift;
                pieces.push_back(std::move(t));
            }
        }
        std::uniform_real_distribution<double> tempo(0.8, 1.25), scale(0.88, 1.12), yaw(-std::numbers::pi, std::numbers::pi);
        for (const auto& p : pieces) {
            targets.push_back(p);
            for (int a = 0; a < augment; ++a) {
                MotionClip c = p.clip;
                std::string tag;
                if (rng() % 2) c = mirrored(c), tag += "m";
                const double tf = tempo(rng);
                c = tempo_changed(c, tf);
                const double sf = scale(rng);
                c = body_scaled(c, float(sf));
                c = heading_rotated(c, float(yaw(rng)));
                char buf[64];
                std::snprintf(buf, sizeof buf, "_a%d%s_t%.2f_b%.2f", a, tag.c_str(), tf, sf);
                targets.push_back({p.name + buf, "mocap", c});
            }
        }
        for (int s = 0; s < splices && pieces.size() >= 2; ++s) {
            const size_t i = rng() % pieces.size(), j = rng() % pieces.size();
            if (i == j) continue;
            targets.push_back({"splice" + std::to_string(s) + "_" + pieces[i].name + "+" + pieces[j].name, "mocap",
                               spliced(pieces[i].clip, pieces[j].clip, 0.5)});
        }
        // Its own generator, and appended last: a dataset with arm swaps has every other target
        // (and every operator input) of the same seed without them.
        std::mt19937 swap_rng(seed ^ 0x9e3779b9u);
        std::uniform_real_distribution<double> swap_yaw(-std::numbers::pi, std::numbers::pi);
        for (size_t i = 0; i < pieces.size() && pieces.size() >= 2; ++i)
            for (int k = 0; k < arm_swaps; ++k) {
                size_t j = swap_rng() % (pieces.size() - 1);
                if (j >= i) ++j;  // another piece
                MotionClip c = arms_swapped(pieces[i].clip, pieces[j].clip);
                if (swap_rng() % 2) c = mirrored(c);
                c = heading_rotated(c, float(swap_yaw(swap_rng)));
                swapped.push_back({"armswap_" + pieces[i].name + "+" + pieces[j].name + "_" + std::to_string(k), "mocap", c});
            }
    }
    const auto class_list = classes == "all" ? all_motion_classes() : paper_motion_classes();
    std::vector<Target> builtins;
    for (MotionClass mc : class_list)
        for (int k = 0; k < builtin; ++k)
            builtins.push_back({std::string("builtin_") + motion_label(mc) + "_" + std::to_string(k), motion_label(mc),
                                generate_motion(mc, random_motion_params(rng, fps))});
    targets.insert(targets.end(), builtins.begin(), builtins.end());
    targets.insert(targets.end(), swapped.begin(), swapped.end());
    if (targets.empty())
        throw std::runtime_error("no target motions: " + (mocap == "none" ? std::string("--mocap none") : mocap + " gave no usable clip") +
                                 " and --builtin 0; expected at least one");

    fs::create_directories(fs::path(out) / "inputs");
    fs::create_directories(fs::path(out) / "targets");
    std::vector<DatasetEntry> entries;
    double input_seconds = 0;
    std::map<std::string, int> per_mode;
    for (const auto& t : targets) {
        const std::string target_rel = "targets/" + t.name + ".bvh";
        write_bvh((fs::path(out) / target_rel).string(), avatar_bvh_from_clip(t.clip));
        for (OperatorMode m : modes)
            for (const OperatorStyle& style : styles) {
                const OperatorStyle* op = &style;
                SimOptions so;
                so.rate_hz = rate;
                so.seed = rng();
                Recording rec = simulate_operator(t.clip, *op, m, so);
                rec.comments.push_back(" target " + target_rel);
                rec.comments.push_back(strprintf(" tracking latency %.1f ms", double(op->latency_s) * 1000.0));
                const std::string name = op->id + "_" + operator_mode_name(m) + "_" + t.name;
                const std::string input_rel = "inputs/" + name + ".csv";
                write_recording((fs::path(out) / input_rel).string(), rec);
                entries.push_back({name, input_rel, target_rel, op->id, t.label, op->group, operator_mode_name(m)});
                input_seconds += t.clip.duration();
                ++per_mode[operator_mode_name(m)];
            }
    }
    write_dataset_index(out, entries);
    double target_seconds = 0;
    for (const auto& t : targets) target_seconds += t.clip.duration();
    uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(out))
        if (e.is_regular_file()) bytes += e.file_size();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::printf("synth: %s\n", out.c_str());
    std::printf("  mocap: %d files (%d duplicate takes skipped), %.1f min -> %zu targets incl. augmented and spliced\n",
                mocap_files, skipped, mocap_seconds / 60, targets.size() - builtins.size() - swapped.size());
    if (!swapped.empty()) std::printf("  arm swaps: %zu targets\n", swapped.size());
    std::printf("  built-in: %zu targets (%zu classes x %d)\n", builtins.size(), class_list.size(), builtin);
    std::printf("  targets: %zu, %.1f min; clips: %zu (", targets.size(), target_seconds / 60, entries.size());
    for (const auto& [m, n] : per_mode) std::printf(" %s %d", m.c_str(), n);
    std::printf(" ), %.1f min of operator input, %zu operators; %.1f MB; %.1f s\n", input_seconds / 60, styles.size(),
                bytes / 1e6, secs);
    return 0;
}
INTENTBODY_COMMAND("make a dataset from target motions and simulated operators", kSpec, run_synth);
}  // namespace
