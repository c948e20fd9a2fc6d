// `intentbody bvh`: inspect motion files (BVH, or Acclaim .amc with its .asf), retarget them to the
// avatar, and check retargeting.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "cli.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/retarget.h"
#include "motion/still_stance.h"

namespace {
namespace fs = std::filesystem;
using namespace intentbody;

const cli::Spec kSpec{
    .name = "bvh",
    .subcommands = {
        {.name = "info", .positional = {"FILE.bvh|FILE.amc"}, .about = "  Joints, channels, frames, frame rate and rig of the file.\n"},
        {.name = "retarget",
         .positional = {"FILE.bvh|FILE.amc"},
         .options = {
             cli::text("--out", "AVATAR.bvh", "the motion on the 25-joint avatar").needed(),
             cli::text("--joint-map", "MAP.json", "the source rig's joint map").otherwise("the built-in rig it fits"),
             cli::number("--units", "M_PER_UNIT", 1e-6, 1e3, "metres per file unit, with --joint-map").fallback(0.01),
             cli::integer("--drop-first", "N", 0, 1000000000, "frames dropped at the start").otherwise("the rig's own"),
             cli::number("--fps", "F", 1, 1000, "resample to this frame rate").otherwise("the file's"),
             cli::flag("--keep-size", "keep the source's body size (without it: scaled to the avatar)"),
         }},
        {.name = "check",
         .options = {
             cli::text("--mocap", "DIR", "motion folder (BVH and ASF/AMC), searched recursively").fallback(INTENTBODY_SOURCE_DIR "/../shared/data/mocap"),
             cli::integer("--files-per-rig", "N", 1, 1000000000, "at most this many files of each rig").fallback(1000000),
         },
         .about =
             "  Retargets files of every built-in rig found under DIR and prints, per rig and end effector,\n"
             "  the distance between the avatar's joint and the source joint after scaling the source to the\n"
             "  avatar (max and mean over all frames, cm).\n"},
    },
};

const char* kEffectorNames[5] = {"head", "l_wrist", "r_wrist", "l_ankle", "r_ankle"};

JointMap map_for(const cli::Parsed& args, const Bvh& bvh, const std::string& path) {
    JointMap map;
    if (args.given("--joint-map")) {
        map = read_joint_map(args.text("--joint-map"));
        map.unit_to_m = args.number("--units");
    } else {
        const JointMap* m = detect_joint_map(bvh);
        if (!m) throw std::runtime_error(path + ": no built-in joint map fits this skeleton; pass --joint-map MAP.json");
        map = *m;
        if (args.given("--units"))
            throw cli::UsageError("--units goes with --joint-map (built-in rig " + map.name + " has its own unit)");
    }
    if (args.given("--drop-first")) map.drop_first_frames = int(args.integer("--drop-first"));
    check_joint_map(map, bvh, path);
    return map;
}

int info(const cli::Parsed& args) {
    const std::string& path = args.positional()[0];
    const Bvh bvh = read_mocap(path);
    const JointMap* m = detect_joint_map(bvh);
    std::printf("%s: %zu joints, %d channels, %d frames, %.3f s at %.2f fps, rig: %s\n", path.c_str(),
                bvh.joints.size(), bvh.num_channels, bvh.num_frames(), bvh.num_frames() * bvh.frame_time, bvh.fps(),
                is_avatar_bvh(bvh) ? "avatar" : m ? m->name.c_str() : "unknown");
    return 0;
}

int retarget_cmd(const cli::Parsed& args) {
    const std::string out = args.text("--out"), &path = args.positional()[0];
    const Bvh bvh = read_mocap(path);
    const JointMap map = map_for(args, bvh, path);
    RetargetOptions opt;
    opt.keep_source_size = args.flag("--keep-size");
    RetargetStats st;
    MotionClip clip = retarget(bvh, map, opt, &st);
    if (clip.num_frames() == 0)
        throw std::runtime_error(path + ": no frames to write (" + std::to_string(bvh.num_frames()) +
                                 " in the file, --drop-first " + std::to_string(map.drop_first_frames) +
                                 "); expected a BVH with motion");
    if (args.given("--fps")) clip = resampled(clip, args.number("--fps"));
    write_bvh(out, avatar_bvh_from_clip(clip));
    std::printf("%s -> %s: rig %s, %d frames at %.2f fps; end-effector error max/mean (cm):", path.c_str(),
                out.c_str(), map.name.c_str(), clip.num_frames(), clip.fps);
    for (int e = 0; e < 5; ++e) std::printf(" %s %.2f/%.2f", kEffectorNames[e], st.max_error[e] * 100, st.mean_error[e] * 100);
    std::printf("\n");
    return 0;
}

int check(const cli::Parsed& args) {
    const fs::path dir = args.text("--mocap");
    const int per_rig = int(args.integer("--files-per-rig"));
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && is_mocap_file(e.path().string())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    struct Acc {
        int files = 0;
        long frames = 0;
        double max_e[5] = {}, sum_e[5] = {}, max_g[5] = {}, sum_g[5] = {};
        double seconds = 0;
        double floor_lift = 0;  // summed over files
        int stances = 0;        // files with a standing frame
        double out = 0, back = 0;
    };
    std::map<std::string, Acc> acc;
    int worst = 0;
    for (const auto& f : files) {
        const Bvh bvh = read_mocap(f.string());
        const JointMap* m = detect_joint_map(bvh);
        if (!m) {
            std::printf("skip %s: no built-in rig fits\n", f.string().c_str());
            continue;
        }
        Acc& a = acc[m->name];
        if (a.files >= per_rig) continue;
        const auto t0 = std::chrono::steady_clock::now();
        RetargetStats st;
        const MotionClip clip = retarget(bvh, *m, {}, &st);
        a.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++a.files;
        a.floor_lift += st.floor_lift_m;
        if (const std::optional<Stance> s = stance_of(clip)) {
            ++a.stances;
            a.out += s->out_m;
            a.back += s->back_m;
        }
        a.frames += st.frames;
        for (int e = 0; e < 5; ++e) {
            a.max_e[e] = std::max(a.max_e[e], st.max_error[e]);
            a.sum_e[e] += st.mean_error[e] * st.frames;
            a.max_g[e] = std::max(a.max_g[e], st.max_global[e]);
            a.sum_g[e] += st.mean_global[e] * st.frames;
        }
    }
    std::printf("end-effector error, cm, max/mean over all frames: avatar joint vs the source joint scaled chain by\n"
                "chain to the avatar (root by leg ratio, head from hips, wrist from shoulder, ankle from hip).\n"
                "'global' = avatar joint vs the whole source pose scaled by the leg ratio (proportion differences).\n"
                "'floor' = how far the clips were raised to stand on the floor (mean, cm); 'stance' = where the\n"
                "people stand (files with a standing frame: the ankles' mean offset from under the hips, cm at\n"
                "the 1.75 m avatar's size; motion/still_stance.h stance_of).\n");
    Acc all;
    for (const auto& [name, a] : acc) {
        std::printf("%-12s %3d files %7ld frames %5.1f s\n", name.c_str(), a.files, a.frames, a.seconds);
        std::printf("    error  ");
        for (int e = 0; e < 5; ++e) {
            std::printf(" %s %.3f/%.3f", kEffectorNames[e], a.max_e[e] * 100, a.frames ? a.sum_e[e] / a.frames * 100 : 0.0);
            if (a.max_e[e] > 0.01) worst = 1;
        }
        std::printf("\n    global ");
        for (int e = 0; e < 5; ++e)
            std::printf(" %s %.1f/%.1f", kEffectorNames[e], a.max_g[e] * 100, a.frames ? a.sum_g[e] / a.frames * 100 : 0.0);
        std::printf("\n    floor %+.1f  stance %d files: out %.1f back %.1f\n", 100 * a.floor_lift / std::max(1, a.files), a.stances,
                    100 * a.out / std::max(1, a.stances), 100 * a.back / std::max(1, a.stances));
        all.stances += a.stances;
        all.out += a.out;
        all.back += a.back;
    }
    std::printf("stance over all rigs, %d files: out %.1f back %.1f cm\n", all.stances, 100 * all.out / std::max(1, all.stances),
                100 * all.back / std::max(1, all.stances));
    std::printf(worst ? "FAIL: some end effector is more than 1 cm off\n" : "OK: every end effector within 1 cm\n");
    return worst;
}

int run_bvh(const cli::Parsed& args) {
    const std::string& sub = args.subcommand();
    if (sub == "info") return info(args);
    if (sub == "retarget") return retarget_cmd(args);
    return check(args);  // parse() accepts only the subcommands of kSpec
}
INTENTBODY_COMMAND("inspect, retarget and check motion files (BVH, ASF/AMC)", kSpec, run_bvh);
}  // namespace
