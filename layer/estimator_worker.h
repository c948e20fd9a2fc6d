// The estimator off the app's threads. One worker per session: a thread reads the session's
// tracking buffer, runs the Estimator (estimator/estimator.h; it also smooths the body and, in
// standing-direct mode, fits head and hands to the tracked points) and publishes the latest two
// body frames in a seqlock. locate() - called from
// any app thread, any number at once - copies them without locks or allocation and interpolates,
// or extrapolates up to max_extrapolation_s, to the requested time.
// A missing or corrupt model leaves the worker inactive (one clear log line); locate() then
// reports "not active" and the app runs on.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/model.h"
#include "estimator/network.h"
#include "estimator/skeleton.h"
#include "layer/joint_map.h"
#include "layer/seqlock.h"
#include "layer/tracking_buffer.h"

namespace intentbody::layer {

struct WorkerOptions {
    std::string model_path;           // .safetensors; "" = no model (inactive)
    // Seated or standing decided from the headset (estimator/mode_switch.h): model_path is then the
    // seated-intent model and standing_model_path the standing-direct one (estimator.seated ignored).
    bool auto_mode = false;
    std::string standing_model_path;
    // Handed whole to the Estimator (smoothing capped at 1); here smoothing defaults to off.
    EstimatorOptions estimator{.smoothing = 0.f};
    double max_extrapolation_s = 0.05;
    double stale_after_s = 0.5;       // no input newer than this before the requested time: inactive
    double max_backlog_s = 0.2;       // behind by more than this: skip to the newest input
    // > 0 (config "deterministic"): locate() first waits up to this long for the worker to read all
    // input so far (wait_until_idle), and no input is skipped.
    double wait_for_input_s = 0.0;
    // Tests and tools may hand the model over directly instead of a path (auto mode: the seated
    // one; standing_model_source the standing one).
    std::function<Model()> model_source, standing_model_source;
    // A user's adaptation of the model (config "adaptation", model_file.h); "" = none. Watched while
    // the worker runs: a new or changed file is applied within adaptation_poll_s without a restart
    // of the body, a removed one puts the model's own weights back, a bad one is logged and ignored.
    std::string adaptation_path;
    double adaptation_poll_s = 1.0;
    // The live view (layer/live_view.h): 0 = off, else every published body is also sent to
    // 127.0.0.1 on this UDP port, with the application's name.
    unsigned short live_port = 0;
    std::string live_app;
};

// The avatar and the joint maps built on it; immutable once published. A new rig (generation + 1)
// replaces the old one when the skeleton changes (e.g. the model's skeleton differs from the default).
struct BodyRig {
    uint32_t generation = 1;
    Skeleton avatar;
    JointMap fb, meta, htc;
    explicit BodyRig(const Skeleton& s, uint32_t gen)
        : generation(gen), avatar(s), fb(JointSet::kFB, s), meta(JointSet::kMetaFullBody, s), htc(JointSet::kHTC, s) {}
    const JointMap& map(JointSet set) const {
        return set == JointSet::kFB ? fb : set == JointSet::kMetaFullBody ? meta : htc;
    }
};

// The avatar at one requested time (world = the session's base space).
struct AvatarPose {
    bool active = false;       // a frame exists, head tracking is valid (in the input read and the newest) and input is recent
    float confidence = 0.f;    // [0, 1]
    double time = 0.0;         // the time the pose represents (requested time unless clamped)
    double frame_time = 0.0;   // time of the newest estimator frame
    uint32_t input_flags = 0;  // TrackingFlags of the newest input sample
    std::array<Eigen::Vector3f, kNumAvatarJoints> p;
    std::array<Eigen::Quaternionf, kNumAvatarJoints> q;
};

class EstimatorWorker {
public:
    enum class Status : int { kLoading, kActive, kInactive };

    EstimatorWorker(const TrackingBuffer& input, WorkerOptions options);
    ~EstimatorWorker();  // stops and joins the thread
    EstimatorWorker(const EstimatorWorker&) = delete;
    EstimatorWorker& operator=(const EstimatorWorker&) = delete;

    Status status() const { return status_.load(std::memory_order_acquire); }
    // Any thread; lock-free, no allocation. False (and out->active false) when there is no frame yet.
    bool locate(double t, AvatarPose* out) const;
    const BodyRig& rig() const { return *rig_.load(std::memory_order_acquire); }
    // The rig of an earlier or the current generation (xrGetBodySkeletonHTC asks for one by id);
    // null for one never published.
    const BodyRig* rig(uint32_t generation) const {
        return generation >= 1 && generation <= kMaxRigs ? by_generation_[generation - 1].load(std::memory_order_acquire)
                                                         : nullptr;
    }

    uint64_t frames_published() const { return frames_.load(std::memory_order_relaxed); }
    // How many times the adapted weights changed (an adaptation applied or removed) since the model loaded.
    uint64_t adaptation_changes() const { return adaptation_changes_.load(std::memory_order_relaxed); }
    uint64_t samples_skipped() const { return skipped_.load(std::memory_order_relaxed); }
    // Blocks until the worker has consumed every sample pushed so far (or timeout); for tests/tools.
    bool wait_until_idle(double timeout_s) const;

    // The published unit: plain floats so the seqlock copy is well defined.
    struct Snapshot {
        double t = 0.0;
        float p[kNumAvatarJoints][3];
        float q[kNumAvatarJoints][4];  // x, y, z, w
    };

private:
    struct Published {
        Snapshot older, newer;
        uint32_t count = 0;  // frames so far, saturating at 2
        uint32_t flags = 0;  // flags of the input that produced `newer`
    };
    void run();
    void publish(const Snapshot& s, uint32_t flags);
    void publish_rig(const Skeleton& avatar);
    bool read_published(Published* out) const;

    const TrackingBuffer& input_;
    WorkerOptions opt_;
    std::atomic<Status> status_{Status::kLoading};
    // A worker publishes at most three rigs: the default avatar, the model's if it differs, the user's
    // measured size (auto_height).
    static constexpr uint32_t kMaxRigs = 3;
    std::atomic<const BodyRig*> rig_{nullptr};
    std::array<std::unique_ptr<BodyRig>, kMaxRigs> rigs_;  // keeps every published rig alive
    std::array<std::atomic<const BodyRig*>, kMaxRigs> by_generation_{};
    Seqlock<Published> published_;  // version = frames published before it
    std::atomic<uint32_t> last_flags_{0};
    std::atomic<double> last_input_t_{0.0};
    std::atomic<uint64_t> consumed_{0};
    std::atomic<uint64_t> frames_{0}, skipped_{0}, adaptation_changes_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace intentbody::layer
