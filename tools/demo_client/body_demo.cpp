#include "body_demo.h"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "estimator/estimator.h"
#include "estimator/model.h"
#include "estimator/recording.h"
#include "view_page.h"
#include "fb_joint_side.h"
#include "sheet_svg.h"

namespace demo {
namespace {

namespace fs = std::filesystem;

// The newest models/*.safetensors of the source tree, or "".
std::string newest_shipped_model() {
    std::string best;
    fs::file_time_type best_time{};
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(INTENTBODY_SOURCE_DIR) / "models", ec)) {
        if (e.path().extension() != ".safetensors") continue;
        const auto t = fs::last_write_time(e.path(), ec);
        if (best.empty() || t > best_time) {
            best = e.path().string();
            best_time = t;
        }
    }
    return best;
}

}  // namespace

bool BodyDemo::prepare(const std::string& out_dir, const std::string& model, const std::string& mode,
                       ClientOptions* opt) {
    out_dir_ = out_dir;
    fs::create_directories(out_dir);
    const std::string path = model.empty() ? newest_shipped_model() : model;
    if (path.empty()) {
        std::fprintf(stderr, "demo: no model given and none in %s/models/: pass --model FILE\n", INTENTBODY_SOURCE_DIR);
        return false;
    }
    model_note_ = "model " + path;
    std::string use_mode = mode;
    if (use_mode.empty()) {  // the mode the model was trained for, else seated-intent
        try {
            use_mode = intentbody::load_model(path).meta.mode;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "demo: cannot read the model (%s); the layer will report the body inactive\n", e.what());
        }
        if (use_mode != "standing-direct") use_mode = "seated-intent";
    }
    model_note_ += " (" + use_mode + ")";
    std::printf("demo: %s\n", model_note_.c_str());
    const std::string config = (fs::path(out_dir) / "intentbody.json").string();
    // live_view: `intentbody view --live` in another terminal shows the demo's avatar as it runs.
    std::ofstream(config) << "{\n  \"model\": \"" << path << "\",\n  \"mode\": \"" << use_mode
                          << "\",\n  \"log_level\": \"info\",\n  \"live_view\": true\n}\n";
    setenv("INTENTBODY_CONFIG", config.c_str(), 1);
    if (!body_client::instance_extension_offered(XR_FB_BODY_TRACKING_EXTENSION_NAME)) {
        std::fprintf(stderr, "demo: XR_FB_body_tracking is not offered (is the IntentBody layer enabled?)\n");
        return false;
    }
    opt->extensions.push_back(XR_FB_BODY_TRACKING_EXTENSION_NAME);
    full_body_ = body_client::instance_extension_offered(XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME);
    if (full_body_) opt->extensions.push_back(XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME);
    joint_count_ = full_body_ ? uint32_t(XR_FULL_BODY_JOINT_COUNT_META) : uint32_t(XR_BODY_JOINT_COUNT_FB);
    opt->on_session_begin = [this](XrInstance i, XrSession s) { begin(i, s); };
    opt->on_frame = [this](XrTime t) { frame(t); };
    opt->on_session_end = [this] { end(); };
    return true;
}

void BodyDemo::begin(XrInstance instance, XrSession session) {
    session_ = session;
    if (XR_FAILED(fns_.load_fb(instance))) {
        std::fprintf(stderr, "demo: the body-tracking functions are not available\n");
        return;
    }
    XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
    rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
    rs.poseInReferenceSpace.orientation.w = 1.f;
    xrCreateReferenceSpace(session, &rs, &stage_);
    XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
    ci.bodyJointSet = full_body_ ? XR_BODY_JOINT_SET_FULL_BODY_META : XR_BODY_JOINT_SET_DEFAULT_FB;
    if (XR_FAILED(fns_.create_fb(session, &ci, &tracker_))) {
        std::fprintf(stderr, "demo: xrCreateBodyTrackerFB failed\n");
        tracker_ = XR_NULL_HANDLE;
        return;
    }
    std::vector<XrBodySkeletonJointFB> sk(joint_count_);
    XrBodySkeletonFB skel{XR_TYPE_BODY_SKELETON_FB};
    skel.jointCount = joint_count_;
    skel.joints = sk.data();
    if (XR_SUCCEEDED(fns_.skeleton_fb(tracker_, &skel)))
        for (const auto& j : sk) parents_.push_back(j.parentJoint);
    std::printf("demo: body tracker created (%s, %u joints)\n",
                full_body_ ? "XR_BODY_JOINT_SET_FULL_BODY_META" : "XR_BODY_JOINT_SET_DEFAULT_FB", joint_count_);
}

void BodyDemo::frame(XrTime time) {
    if (tracker_ == XR_NULL_HANDLE) return;
    body_client::FBJoints l(joint_count_, stage_, time);
    if (XR_FAILED(l.locate(fns_.locate_fb, tracker_))) {
        ++failures_;
        return;
    }
    frames_.push_back({time, l.out.isActive == XR_TRUE, l.out.confidence, std::move(l.joints)});
}

void BodyDemo::end() {
    if (tracker_ != XR_NULL_HANDLE) fns_.destroy_fb(tracker_);
    if (stage_ != XR_NULL_HANDLE) xrDestroySpace(stage_);
    tracker_ = XR_NULL_HANDLE;
    stage_ = XR_NULL_HANDLE;
}

bool BodyDemo::finish(const std::string& recording_path) {
    end();
    int active = 0;
    for (const auto& f : frames_) active += f.active ? 1 : 0;
    std::printf("demo: %zu frames located, %d with an active body, %d failed calls\n", frames_.size(), active, failures_);
    if (frames_.empty()) return false;

    const std::string csv = (fs::path(out_dir_) / "body_joints.csv").string();
    if (std::FILE* f = std::fopen(csv.c_str(), "w")) {
        std::fprintf(f, "# joints located by xrLocateBodyJointsFB in STAGE; %s\n", model_note_.c_str());
        std::fprintf(f, "frame,time_ns,active,confidence,joint,parent,px,py,pz,qx,qy,qz,qw,flags\n");
        for (size_t k = 0; k < frames_.size(); ++k)
            for (uint32_t j = 0; j < joint_count_; ++j) {
                const auto& l = frames_[k].joints[j];
                std::fprintf(f, "%zu,%lld,%d,%.3f,%u,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%llu\n", k,
                             static_cast<long long>(frames_[k].time), frames_[k].active ? 1 : 0, frames_[k].confidence, j,
                             j < parents_.size() ? parents_[j] : -1, l.pose.position.x, l.pose.position.y,
                             l.pose.position.z, l.pose.orientation.x, l.pose.orientation.y, l.pose.orientation.z,
                             l.pose.orientation.w, static_cast<unsigned long long>(l.locationFlags));
            }
        std::fclose(f);
    }
    const std::string json = (fs::path(out_dir_) / "body_joints.json").string();
    if (std::FILE* f = std::fopen(json.c_str(), "w")) {
        std::fprintf(f, "{\"joint_set\": \"%s\", \"space\": \"STAGE\", \"note\": \"%s\", \"parents\": [",
                     full_body_ ? "XR_BODY_JOINT_SET_FULL_BODY_META" : "XR_BODY_JOINT_SET_DEFAULT_FB", model_note_.c_str());
        for (size_t j = 0; j < parents_.size(); ++j) std::fprintf(f, "%s%d", j ? "," : "", parents_[j]);
        std::fprintf(f, "],\n \"frames\": [\n");
        for (size_t k = 0; k < frames_.size(); ++k) {
            std::fprintf(f, "  {\"time_ns\": %lld, \"active\": %s, \"confidence\": %.3f, \"positions\": [",
                         static_cast<long long>(frames_[k].time), frames_[k].active ? "true" : "false", frames_[k].confidence);
            for (uint32_t j = 0; j < joint_count_; ++j) {
                const auto& p = frames_[k].joints[j].pose.position;
                std::fprintf(f, "%s[%.4f,%.4f,%.4f]", j ? "," : "", p.x, p.y, p.z);
            }
            std::fprintf(f, "]}%s\n", k + 1 < frames_.size() ? "," : "");
        }
        std::fprintf(f, " ]\n}\n");
        std::fclose(f);
    }

    // The tracked head and hands, from the layer's recording (t from its xr_time_origin_ns).
    intentbody::Recording rec;
    long long origin = 0;
    try {
        rec = intentbody::read_recording(recording_path);
        for (const auto& c : rec.comments)
            if (c.rfind("xr_time_origin_ns=", 0) == 0) origin = std::atoll(c.c_str() + 18);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "demo: no recording for the tracked points (%s)\n", e.what());
    }
    auto tracked_at = [&](XrTime t, intentbody::TrackingSample* out) {
        if (rec.samples.empty() || origin == 0) return false;
        const intentbody::TrackingSample* near = intentbody::sheet::sample_near(rec.samples, double(t - origin) * 1e-9);
        if (near) *out = *near;
        return near != nullptr;
    };

    // The sheet: 8 evenly spaced frames, front view (x, y) above side view (-z, y).
    std::vector<size_t> pool;
    for (size_t k = 0; k < frames_.size(); ++k)
        if (frames_[k].active) pool.push_back(k);
    if (pool.empty())
        for (size_t k = 0; k < frames_.size(); ++k) pool.push_back(k);
    intentbody::sheet::Sheet sheet;
    sheet.title = std::string("IntentBody demo: XR_FB_body_tracking") + (full_body_ ? " + full body" : "") +
                  " through loader + layer + mock runtime; " + model_note_;
    sheet.subtitle = intentbody::sheet::kLegend;
    auto v3 = [](const XrVector3f& p) { return Eigen::Vector3f(p.x, p.y, p.z); };
    for (size_t pick : intentbody::sheet::evenly_spaced(pool.size(), 8)) {
        const Frame& fr = frames_[pool[pick]];
        intentbody::sheet::Frame out;
        const auto& root = fr.joints[XR_BODY_JOINT_ROOT_FB].pose.position;
        out.centre = v3(root);
        for (uint32_t j = 0; j < joint_count_ && j < parents_.size(); ++j) {
            const int p = parents_[j];
            if (p < 0) continue;
            out.bones.push_back({v3(fr.joints[j].pose.position), v3(fr.joints[size_t(p)].pose.position), fb_joint_side(j),
                                 fb_joint_is_finger(j)});
        }
        out.has_head = true;
        out.head = v3(fr.joints[XR_BODY_JOINT_HEAD_FB].pose.position);
        out.has_tracked = tracked_at(fr.time, &out.tracked);
        char label[64];
        std::snprintf(label, sizeof label, "t = %.2f s %s", double(fr.time - frames_.front().time) * 1e-9,
                      fr.active ? "" : "(inactive)");
        out.label = label;
        sheet.frames.push_back(std::move(out));
    }
    const std::string svg = (fs::path(out_dir_) / "body_sheet.svg").string();
    // The replay of what the app received (tools/view_page.h): `intentbody view --open` shows it in
    // 3D or renders it (scripts/demo does).
    intentbody::view::Replay replay;
    replay.title = sheet.title;
    replay.fps = 90.0;
    for (uint32_t j = 0; j < joint_count_ && j < parents_.size(); ++j) {
        replay.names.push_back("FB" + std::to_string(j));
        replay.parents.push_back(parents_[j]);
    }
    intentbody::view::Track located{"located", "#4aa3ff", {}};
    for (size_t k : pool) {
        for (size_t j = 0; j < replay.names.size(); ++j) located.positions.push_back(v3(frames_[k].joints[j].pose.position));
        intentbody::TrackingSample tracked;
        if (!tracked_at(frames_[k].time, &tracked)) tracked.flags = 0;
        replay.markers.push_back(tracked);
    }
    replay.tracks.push_back(std::move(located));
    const std::string replay_path = (fs::path(out_dir_) / "body_replay.json").string();
    try {
        intentbody::sheet::write_svg(svg, sheet);
        std::ofstream(replay_path) << intentbody::view::to_json(replay);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "demo: %s\n", e.what());
        return false;
    }
    std::printf("demo: joints per frame: %s and %s\n", csv.c_str(), json.c_str());
    std::printf("demo: picture: %s; replay: %s\n", svg.c_str(), replay_path.c_str());
    return true;
}

}  // namespace demo
