#include "motion/synth_dataset.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>

#include "estimator/rotation.h"
#include "estimator/text_util.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/dataset.h"
#include "motion/retarget.h"

namespace intentbody {
namespace {
namespace fs = std::filesystem;

struct Target {
    std::string name, label;
    MotionClip clip;
};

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

// Every take of the folder once (BVH or Acclaim .amc; a take both converted to BVH and raw is read
// from the file that sorts first, the conversion), on the avatar at the target rate, cut into pieces of at most
// `segment_s` that each start above the origin facing -Z, like the built-in motions.
std::vector<Target> mocap_pieces(const SynthOptions& opt, SynthReport* rep) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(opt.mocap_dir))
        if (e.is_regular_file() && is_mocap_file(e.path().string())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::set<std::string> seen;
    std::vector<Target> pieces;
    for (const auto& f : files) {
        if (!seen.insert(take_id(f)).second) {
            ++rep->duplicate_takes;
            continue;
        }
        const Bvh bvh = read_mocap(f.string());
        const JointMap* map = detect_joint_map(bvh);
        if (!map) {
            if (opt.note) opt.note(f.string() + ": no built-in rig fits");
            continue;
        }
        const MotionClip clip = resampled(retarget(bvh, *map), opt.fps);
        ++rep->mocap_files;
        rep->mocap_seconds += clip.duration();
        const int per = std::max(2, int(opt.segment_s * opt.fps));
        for (int first = 0, k = 0; first + int(opt.fps) < clip.num_frames(); first += per, ++k) {
            Target t{safe(fs::relative(f, opt.mocap_dir).replace_extension().string()) + "_s" + std::to_string(k), "mocap",
                     sub_clip(clip, first, per + 1)};
            t.clip = heading_rotated(t.clip, -heading_of(t.clip.frame_rotations(0)[0]));
            const Eigen::Vector3f shift(-t.clip.root[0].x(), 0.f, -t.clip.root[0].z());
            for (auto& r : t.clip.root) r += shift;
            if (opt.in_place_m > 0 && !is_in_place(t.clip, opt.in_place_m)) {
                ++rep->not_in_place;
                continue;
            }
            pieces.push_back(std::move(t));
        }
    }
    return pieces;
}

// Each piece, its augmented variants (mirror, tempo, body size, heading), then the splices.
void add_augmented_and_spliced(const std::vector<Target>& pieces, const SynthOptions& opt, std::mt19937& rng,
                               std::vector<Target>* targets) {
    std::uniform_real_distribution<double> tempo(0.8, 1.25), scale(0.88, 1.12), yaw(-std::numbers::pi, std::numbers::pi);
    for (const auto& p : pieces) {
        targets->push_back(p);
        for (int a = 0; a < opt.augment; ++a) {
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
            targets->push_back({p.name + buf, "mocap", c});
        }
    }
    for (int s = 0; s < opt.splices && pieces.size() >= 2; ++s) {
        const size_t i = rng() % pieces.size(), j = rng() % pieces.size();
        if (i == j) continue;
        targets->push_back({"splice" + std::to_string(s) + "_" + pieces[i].name + "+" + pieces[j].name, "mocap",
                            spliced(pieces[i].clip, pieces[j].clip, 0.5)});
    }
}

// Its own generator, and appended last: a dataset with arm swaps has every other target (and
// every operator input) of the same seed without them.
std::vector<Target> arm_swapped_targets(const std::vector<Target>& pieces, const SynthOptions& opt) {
    std::vector<Target> swapped;
    std::mt19937 swap_rng(opt.seed ^ 0x9e3779b9u);
    std::uniform_real_distribution<double> swap_yaw(-std::numbers::pi, std::numbers::pi);
    for (size_t i = 0; i < pieces.size() && pieces.size() >= 2; ++i)
        for (int k = 0; k < opt.arm_swaps; ++k) {
            size_t j = swap_rng() % (pieces.size() - 1);
            if (j >= i) ++j;  // another piece
            MotionClip c = arms_swapped(pieces[i].clip, pieces[j].clip);
            if (swap_rng() % 2) c = mirrored(c);
            c = heading_rotated(c, float(swap_yaw(swap_rng)));
            swapped.push_back({"armswap_" + pieces[i].name + "+" + pieces[j].name + "_" + std::to_string(k), "mocap", c});
        }
    return swapped;
}

std::vector<Target> builtin_targets(const SynthOptions& opt, std::mt19937& rng) {
    std::vector<Target> builtins;
    // A target serves every mode: people's stance where it is standing-direct data.
    const bool direct = std::find(opt.modes.begin(), opt.modes.end(), OperatorMode::kDirect) != opt.modes.end();
    for (MotionClass mc : opt.classes)
        for (int k = 0; k < opt.builtin; ++k) {
            MotionParams mp = random_motion_params(rng, opt.fps);
            mp.people_stance = direct;
            builtins.push_back({std::string("builtin_") + motion_label(mc) + "_" + std::to_string(k), motion_label(mc),
                                generate_motion(mc, mp)});
        }
    return builtins;
}

// Each target's BVH and, per mode and operator, the operator's simulated input; the index last.
void write_dataset(const std::string& out_dir, const std::vector<Target>& targets, const SynthOptions& opt,
                   std::mt19937& rng, SynthReport* rep) {
    fs::create_directories(fs::path(out_dir) / "inputs");
    fs::create_directories(fs::path(out_dir) / "targets");
    std::vector<DatasetEntry> entries;
    for (const auto& t : targets) {
        const std::string target_rel = "targets/" + t.name + ".bvh";
        write_bvh((fs::path(out_dir) / target_rel).string(), avatar_bvh_from_clip(t.clip));
        for (OperatorMode m : opt.modes)
            for (const OperatorStyle& op : opt.operators) {
                SimOptions so;
                so.rate_hz = opt.rate_hz;
                so.seed = rng();
                Recording rec = simulate_operator(t.clip, op, m, so);
                rec.comments.push_back(" target " + target_rel);
                rec.comments.push_back(strprintf(" tracking latency %.1f ms", double(op.latency_s) * 1000.0));
                const std::string name = op.id + "_" + operator_mode_name(m) + "_" + t.name;
                const std::string input_rel = "inputs/" + name + ".csv";
                write_recording((fs::path(out_dir) / input_rel).string(), rec);
                entries.push_back({name, input_rel, target_rel, op.id, t.label, op.group, operator_mode_name(m)});
                rep->input_seconds += t.clip.duration();
                ++rep->clips_per_mode[operator_mode_name(m)];
            }
    }
    write_dataset_index(out_dir, entries);
    rep->clips = entries.size();
}

}  // namespace

bool is_in_place(const MotionClip& clip, double radius_m) {
    const float lowest = kInPlaceLowestHips * rest_positions(default_skeleton())[kHips].y();
    for (const auto& r : clip.root)
        if (std::hypot(r.x() - clip.root[0].x(), r.z() - clip.root[0].z()) > radius_m || r.y() < lowest) return false;
    return true;
}

SynthReport make_synth_dataset(const std::string& out_dir, const SynthOptions& opt) {
    SynthReport rep;
    std::mt19937 rng(opt.seed);
    // Targets shared by every operator and mode (one BVH each).
    std::vector<Target> targets, swapped;
    if (!opt.mocap_dir.empty()) {
        if (!fs::is_directory(opt.mocap_dir)) throw std::runtime_error(opt.mocap_dir + ": not a directory");
        const std::vector<Target> pieces = mocap_pieces(opt, &rep);
        add_augmented_and_spliced(pieces, opt, rng, &targets);
        swapped = arm_swapped_targets(pieces, opt);
    }
    rep.mocap_targets = targets.size();
    const std::vector<Target> builtins = builtin_targets(opt, rng);
    targets.insert(targets.end(), builtins.begin(), builtins.end());
    targets.insert(targets.end(), swapped.begin(), swapped.end());
    rep.builtin_targets = builtins.size();
    rep.arm_swap_targets = swapped.size();
    rep.targets = targets.size();
    if (targets.empty())
        throw std::runtime_error("no target motions: " +
                                 (opt.mocap_dir.empty() ? std::string("no mocap folder") : opt.mocap_dir + " gave no usable clip") +
                                 " and no built-in clips; expected at least one");
    for (const auto& t : targets) rep.target_seconds += t.clip.duration();
    write_dataset(out_dir, targets, opt, rng, &rep);
    return rep;
}

}  // namespace intentbody
