// The avatar part of intentbody-demo: enables XR_FB_body_tracking (and the full-body joint set
// when offered), creates a body tracker, locates the joints in STAGE every frame, then writes them
// to CSV and JSON and draws an SVG sheet of evenly spaced frames: the tracked head and hands (from
// the layer's recording) beside the avatar skeleton, front and side views.
#pragma once
#include <openxr/openxr.h>

#include <string>
#include <vector>

#include "body_tracking_client.h"
#include "headless_client.h"

namespace demo {

class BodyDemo {
public:
    // Picks the model (explicit path; else the newest models/*.safetensors; else a random model,
    // announced as such), writes the layer config into `out_dir` and points INTENTBODY_CONFIG at
    // it, and hooks itself into `opt`. False (with a message) if the layer does not offer body tracking.
    bool prepare(const std::string& out_dir, const std::string& model, const std::string& mode, ClientOptions* opt);
    // Writes body_joints.csv, body_joints.json and body_sheet.svg; prints where they are.
    bool finish(const std::string& recording_path);

private:
    void begin(XrInstance instance, XrSession session);
    void frame(XrTime time);
    void end();

    struct Frame {
        XrTime time = 0;
        bool active = false;
        float confidence = 0.f;
        std::vector<XrBodyJointLocationFB> joints;
    };
    std::string out_dir_, model_note_;
    bool full_body_ = false;
    uint32_t joint_count_ = XR_BODY_JOINT_COUNT_FB;
    XrSession session_ = XR_NULL_HANDLE;
    XrSpace stage_ = XR_NULL_HANDLE;
    XrBodyTrackerFB tracker_ = XR_NULL_HANDLE;
    body_client::BodyTrackingFns fns_;
    std::vector<int> parents_;
    std::vector<Frame> frames_;
    int failures_ = 0;
};

}  // namespace demo
