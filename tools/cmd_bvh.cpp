// `intentbody bvh`: inspect BVH files, retarget them to the avatar, and check retargeting.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include "cli.h"
#include "motion/bvh.h"
#include "motion/retarget.h"

namespace {
namespace fs = std::filesystem;
using namespace intentbody;

const char* kUsage =
    "usage: intentbody bvh info FILE.bvh\n"
    "       intentbody bvh retarget FILE.bvh --out AVATAR.bvh [--joint-map MAP.json] [--units M_PER_UNIT]\n"
    "                                        [--drop-first N] [--fps F] [--keep-size]\n"
    "       intentbody bvh check [--mocap DIR] [--files-per-rig N]\n"
    "  check: retargets files of every built-in rig found under DIR (default ../shared/data/mocap)\n"
    "  and prints, per rig and end effector, the distance between the avatar's joint and the\n"
    "  source joint after scaling the source to the avatar (max and mean over all frames, cm).\n";

const char* kEffectorNames[5] = {"head", "l_wrist", "r_wrist", "l_ankle", "r_ankle"};

JointMap map_for(const cli::Args& args, const Bvh& bvh, const std::string& path) {
    const std::string map_path = cli::option(args, "--joint-map");
    JointMap map;
    if (!map_path.empty()) {
        map = read_joint_map(map_path);
        map.unit_to_m = cli::number_option(args, "--units", 0.01, 1e-6, 1e3);
    } else {
        const JointMap* m = detect_joint_map(bvh);
        if (!m) throw std::runtime_error(path + ": no built-in joint map fits this skeleton; pass --joint-map MAP.json");
        map = *m;
        if (!cli::option(args, "--units").empty())  // was ignored silently
            throw cli::UsageError("--units goes with --joint-map (built-in rig " + map.name + " has its own unit)");
    }
    // Applies to a built-in rig too (it was read only with --joint-map and ignored otherwise).
    map.drop_first_frames = int(cli::int_option(args, "--drop-first", map.drop_first_frames, 0, 1000000000));
    check_joint_map(map, bvh, path);
    return map;
}

int info(const cli::Args& args) {
    if (args.size() < 2) return cli::usage_error(kUsage);
    const Bvh bvh = read_bvh(args[1]);
    const JointMap* m = detect_joint_map(bvh);
    std::printf("%s: %zu joints, %d channels, %d frames, %.3f s at %.2f fps, rig: %s\n", args[1].c_str(),
                bvh.joints.size(), bvh.num_channels, bvh.num_frames(), bvh.num_frames() * bvh.frame_time, bvh.fps(),
                is_avatar_bvh(bvh) ? "avatar" : m ? m->name.c_str() : "unknown");
    return 0;
}

int retarget_cmd(const cli::Args& args) {
    const std::string out = cli::option(args, "--out");
    if (args.size() < 2 || out.empty()) return cli::usage_error(kUsage);
    const Bvh bvh = read_bvh(args[1]);
    const JointMap map = map_for(args, bvh, args[1]);
    RetargetOptions opt;
    opt.keep_source_size = cli::flag(args, "--keep-size");
    RetargetStats st;
    MotionClip clip = retarget(bvh, map, opt, &st);
    if (clip.num_frames() == 0)
        throw std::runtime_error(args[1] + ": no frames to write (" + std::to_string(bvh.num_frames()) +
                                 " in the file, --drop-first " + std::to_string(map.drop_first_frames) +
                                 "); expected a BVH with motion");
    if (!cli::option(args, "--fps").empty()) clip = resampled(clip, cli::number_option(args, "--fps", 30, 1, 1000));
    write_bvh(out, avatar_bvh_from_clip(clip));
    std::printf("%s -> %s: rig %s, %d frames at %.2f fps; end-effector error max/mean (cm):", args[1].c_str(),
                out.c_str(), map.name.c_str(), clip.num_frames(), clip.fps);
    for (int e = 0; e < 5; ++e) std::printf(" %s %.2f/%.2f", kEffectorNames[e], st.max_error[e] * 100, st.mean_error[e] * 100);
    std::printf("\n");
    return 0;
}

int check(const cli::Args& args) {
    const fs::path dir = cli::option(args, "--mocap", INTENTBODY_SOURCE_DIR "/../shared/data/mocap");
    const int per_rig = int(cli::int_option(args, "--files-per-rig", 1000000, 1, 1000000000));
    if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    struct Acc {
        int files = 0;
        long frames = 0;
        double max_e[5] = {}, sum_e[5] = {}, max_g[5] = {}, sum_g[5] = {};
        double seconds = 0;
    };
    std::map<std::string, Acc> acc;
    int worst = 0;
    for (const auto& f : files) {
        const Bvh bvh = read_bvh(f.string());
        const JointMap* m = detect_joint_map(bvh);
        if (!m) {
            std::printf("skip %s: no built-in rig fits\n", f.string().c_str());
            continue;
        }
        Acc& a = acc[m->name];
        if (a.files >= per_rig) continue;
        const auto t0 = std::chrono::steady_clock::now();
        RetargetStats st;
        retarget(bvh, *m, {}, &st);
        a.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++a.files;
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
                "'global' = avatar joint vs the whole source pose scaled by the leg ratio (proportion differences).\n");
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
        std::printf("\n");
    }
    std::printf(worst ? "FAIL: some end effector is more than 1 cm off\n" : "OK: every end effector within 1 cm\n");
    return worst;
}

int run_bvh(const cli::Args& args) {
    const std::string sub = args.empty() ? "" : args[0];
    if (sub == "info") return info(args);
    if (sub == "retarget") return retarget_cmd(args);
    if (sub == "check") return check(args);
    return cli::usage_error(kUsage);
}
INTENTBODY_COMMAND("bvh", "inspect, retarget and check BVH motion files", kUsage, run_bvh);
}  // namespace
