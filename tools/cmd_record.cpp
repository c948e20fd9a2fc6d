// `intentbody record`: add a real recording (the layer's input-recording CSV) and the target clip
// that was shown into a dataset folder (created if needed).
#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/dataset.h"
#include "estimator/recording.h"
#include "motion/retarget.h"

namespace {
namespace fs = std::filesystem;
using namespace intentbody;

const cli::Spec kSpec{
    .name = "record",
    .options = {
        cli::text("--dataset", "DIR", "the dataset folder (created if needed)").needed(),
        cli::text("--input", "REC.csv", "the layer's input recording").needed(),
        cli::text("--target", "CLIP.bvh", "the motion that was shown").needed(),
        cli::text("--operator", "ID", "who performed it").needed(),
        cli::text("--label", "CLASS", "the motion class").needed(),
        cli::choice("--group", {kGroupCreator, kGroupHeldout}, "the operator's group").otherwise("from the id"),
        cli::text("--name", "NAME", "the clip's name").otherwise("the recording's file name"),
        cli::text("--joint-map", "MAP.json", "the target's joint map").otherwise("the avatar or a built-in rig"),
        cli::number("--units", "M_PER_UNIT", 1e-6, 1e3, "metres per target file unit, with --joint-map").fallback(0.01),
    },
    .about =
        "  The recording is checked and copied to DIR/inputs/NAME.csv; the target is retargeted to the avatar\n"
        "  (unless it already is on it) and written to DIR/targets/NAME.bvh; DIR/dataset.json gets the entry.\n",
};

int run_record(const cli::Parsed& args) {
    const std::string dir = args.text("--dataset"), input = args.text("--input"), target = args.text("--target"),
                      op = args.text("--operator"), label = args.text("--label");
    const std::string name = args.given("--name") ? args.text("--name") : fs::path(input).stem().string();
    // The name becomes DIR/inputs/NAME.csv: "../x" or "a/b" would write outside the dataset.
    if (!valid_clip_name(name))
        throw cli::UsageError("--name is '" + name + "', expected a file name of A-Z a-z 0-9 _ - . (pass --name when the "
                              "recording's own name has other characters)");
    if (args.given("--units") && !args.given("--joint-map")) throw cli::UsageError("--units goes with --joint-map");
    const Recording rec = read_recording(input);  // validates the CSV
    if (const std::string note = partial_line_note(rec, input); !note.empty())
        std::fprintf(stderr, "intentbody record: warning: %s\n", note.c_str());
    if (rec.samples.empty()) throw std::runtime_error(input + ": no samples");
    MotionClip clip;
    if (args.given("--joint-map")) {
        JointMap map = read_joint_map(args.text("--joint-map"));
        map.unit_to_m = args.number("--units");
        const Bvh bvh = read_mocap(target);
        check_joint_map(map, bvh, target);
        clip = retarget(bvh, map);
    } else {
        clip = load_target_bvh(target);
    }
    if (clip.num_frames() == 0) throw std::runtime_error(target + ": no frames; expected a BVH with motion");
    std::vector<DatasetEntry> entries;
    if (fs::exists(fs::path(dir) / "dataset.json")) entries = read_dataset_index(dir);
    for (const auto& e : entries)
        if (e.name == name) throw std::runtime_error(dir + "/dataset.json: a clip named '" + name + "' exists; pass --name");
    fs::create_directories(fs::path(dir) / "inputs");
    fs::create_directories(fs::path(dir) / "targets");
    DatasetEntry e{name, "inputs/" + name + ".csv", "targets/" + name + ".bvh", op, label, args.text("--group"), "recorded"};
    if (e.group.empty()) e.group = default_group(op);
    write_recording((fs::path(dir) / e.input).string(), rec);
    write_bvh((fs::path(dir) / e.target).string(), avatar_bvh_from_clip(clip));
    entries.push_back(e);
    write_dataset_index(dir, entries);
    std::printf("record: %s + %s -> %s (%zu samples, %.2f s; target %d frames at %.1f fps), %zu clips in the dataset\n",
                input.c_str(), target.c_str(), dir.c_str(), rec.samples.size(),
                rec.samples.back().t - rec.samples.front().t, clip.num_frames(), clip.fps, entries.size());
    return 0;
}
INTENTBODY_COMMAND("add a recording and the target clip shown into a dataset", kSpec, run_record);
}  // namespace
