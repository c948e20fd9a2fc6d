// intentbody view (--bvh FILE.bvh | --recording REC.csv [--model M.safetensors] [--mode MODE] [--height M])
//                 --out SHEET.svg [--frames N]
// Draws N evenly spaced frames, front and side view, as an SVG sheet (sheet_svg.h, the picture
// intentbody-demo draws): a BVH as the 25-joint avatar (any rig the retargeter reads); a recording
// as its tracked head and hands, and with --model also the body the estimator produces from it
// (Estimator::push on every sample, as the layer and `intentbody eval` run it).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "cli.h"
#include "estimator/estimator.h"
#include "estimator/model.h"
#include "estimator/recording.h"
#include "motion/retarget.h"
#include "estimator/text_util.h"
#include "sheet_svg.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "view",
    .options = {
        cli::text("--bvh", "FILE.bvh", "the motion retargeted to the 25-joint avatar (the avatar's own BVH or a\n"
                                       "built-in rig)"),
        cli::text("--recording", "REC.csv", "the tracked head (green) and hands (orange)"),
        cli::text("--model", "M.safetensors", "with --recording: also the body the estimator produces from it"),
        cli::choice("--mode", {"seated-intent", "standing-direct"}, "with --model").otherwise("the model's own"),
        cli::number("--height", "M", 0.5, 3.0, "with --model: the user's height in metres, as the layer's config").fallback(1.70),
        cli::text("--out", "SHEET.svg", "the SVG sheet").needed(),
        cli::integer("--frames", "N", 1, 100, "evenly spaced frames drawn").fallback(8),
    },
    .about = "  Draws evenly spaced frames, front view above side view, as an SVG sheet.\n",
    .forms = {"view --bvh FILE.bvh --out SHEET.svg [--frames N]",
              "view --recording REC.csv [--model M.safetensors [--mode MODE] [--height M]] --out SHEET.svg [--frames N]"},
};

// Bones of a body on `skeleton` (joint positions `p`), coloured by the joint names' side.
void add_body(const Skeleton& skeleton, const Eigen::Vector3f* p, sheet::Frame* out) {
    for (int j = 0; j < skeleton.size(); ++j) {
        const int parent = skeleton.parents[size_t(j)];
        if (parent < 0) continue;
        const std::string& name = skeleton.names[size_t(j)];
        const sheet::Side side = name.rfind("Left", 0) == 0    ? sheet::Side::kLeft
                                 : name.rfind("Right", 0) == 0 ? sheet::Side::kRight
                                                               : sheet::Side::kCentre;
        out->bones.push_back({p[j], p[parent], side, false});
    }
    const int head = skeleton.index_of("Head"), hips = skeleton.index_of("Hips");
    out->has_head = head >= 0;
    if (head >= 0) out->head = p[head];
    out->centre = p[hips >= 0 ? hips : 0];
}

sheet::Sheet bvh_sheet(const std::string& path, int n) {
    const JointMap* map = nullptr;
    const MotionClip clip = load_target_bvh(path, nullptr, &map);  // throws naming the file for an unknown rig
    if (clip.num_frames() == 0) throw std::runtime_error(path + ": no frames; expected a BVH with motion");
    sheet::Sheet s;
    s.title = "IntentBody view: " + path + " (" + (map ? "rig " + map->name : std::string("avatar BVH")) + ", " +
              std::to_string(clip.num_frames()) + strprintf(" frames at %.1f fps) on the 25-joint avatar", clip.fps);
    s.subtitle = sheet::kLegend;
    std::vector<Eigen::Vector3f> p(size_t(clip.num_joints()));
    std::vector<Eigen::Quaternionf> q(size_t(clip.num_joints()));
    for (size_t f : sheet::evenly_spaced(size_t(clip.num_frames()), n)) {
        clip_pose(clip, int(f), p.data(), q.data());
        sheet::Frame fr;
        add_body(clip.skeleton, p.data(), &fr);
        fr.label = strprintf("t = %.2f s (frame %.0f)", double(f) / clip.fps, double(f));
        s.frames.push_back(std::move(fr));
    }
    return s;
}

sheet::Sheet recording_sheet(const std::string& path, const std::string& model_path, const std::string& mode_arg,
                             float height, int n) {
    const Recording rec = read_recording(path);
    if (const std::string note = partial_line_note(rec, path); !note.empty())
        std::fprintf(stderr, "intentbody view: warning: %s\n", note.c_str());
    if (rec.samples.empty()) throw std::runtime_error(path + ": no samples; expected a recording with head/hand samples");
    const double t0 = rec.samples.front().t;
    sheet::Sheet s;
    s.title = "IntentBody view: " + path + " (" + std::to_string(rec.samples.size()) +
              strprintf(" samples, %.1f s)", rec.samples.back().t - t0);
    s.subtitle = sheet::kLegend;
    if (model_path.empty()) {
        s.title += ", tracked points only";
        for (size_t k : sheet::evenly_spaced(rec.samples.size(), n)) {
            sheet::Frame fr;
            fr.centre = rec.samples[k].head.position;
            fr.has_tracked = true;
            fr.tracked = rec.samples[k];
            fr.label = strprintf("t = %.2f s", rec.samples[k].t - t0);
            s.frames.push_back(std::move(fr));
        }
        return s;
    }
    if (std::none_of(rec.samples.begin(), rec.samples.end(), [](const TrackingSample& x) { return x.flags & kHeadValid; }))
        throw std::runtime_error(path + ": the head is not tracked in any of the " + std::to_string(rec.samples.size()) +
                                 " samples (flags bit 1 never set); expected the headset tracked for the model to run");
    Model model = load_model(model_path);
    std::string mode = mode_arg.empty() ? model.meta.mode : mode_arg;
    if (mode != "standing-direct") mode = "seated-intent";
    EstimatorOptions eo;  // the layer's defaults, as eval runs it
    eo.seated = mode == "seated-intent";
    eo.user_height_m = height;
    std::unique_ptr<Estimator> est;
    try {
        est = std::make_unique<Estimator>(std::move(model), eo);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(model_path + ": " + e.what());
    }
    const Skeleton& sk = est->skeleton();
    const size_t J = size_t(sk.size());
    std::vector<double> times;
    std::vector<Eigen::Vector3f> positions;  // J per produced frame
    BodyFrame frame;
    for (const TrackingSample& x : rec.samples) {
        if (!est->push(x, &frame) || !frame.valid) continue;
        times.push_back(frame.t);
        positions.insert(positions.end(), frame.positions.begin(), frame.positions.begin() + J);
    }
    if (times.empty())
        throw std::runtime_error(path + ": the estimator produced no body frame from " +
                                 std::to_string(rec.samples.size()) + " samples; expected a longer recording");
    s.title += "; model " + model_path + " (" + mode + strprintf(", user height %.2f m)", height);
    for (size_t k : sheet::evenly_spaced(times.size(), n)) {
        sheet::Frame fr;
        add_body(sk, positions.data() + k * J, &fr);
        if (const TrackingSample* x = sheet::sample_near(rec.samples, times[k])) {
            fr.has_tracked = true;
            fr.tracked = *x;
        }
        fr.label = strprintf("t = %.2f s", times[k] - t0);
        s.frames.push_back(std::move(fr));
    }
    return s;
}

int run_view(const cli::Parsed& args) {
    const std::string bvh = args.text("--bvh"), rec = args.text("--recording"), out = args.text("--out"),
                      model = args.text("--model"), mode = args.text("--mode");
    if (bvh.empty() == rec.empty()) cli::usage_error("expected --bvh or --recording (one of them)");
    if (!bvh.empty() && (!model.empty() || !mode.empty())) cli::usage_error("--model and --mode go with --recording");
    if (model.empty() && (!mode.empty() || args.given("--height"))) cli::usage_error("--mode and --height go with --model");
    const int n = int(args.integer("--frames"));
    const float h = float(args.number("--height"));  // metres
    const sheet::Sheet s = bvh.empty() ? recording_sheet(rec, model, mode, h, n) : bvh_sheet(bvh, n);
    sheet::write_svg(out, s);
    std::printf("%s: %zu frames of %s\n", out.c_str(), s.frames.size(), (bvh.empty() ? rec : bvh).c_str());
    return 0;
}

INTENTBODY_COMMAND("draw frames of a BVH or a recording (and a model's body) as an SVG sheet", kSpec, run_view);

}  // namespace
