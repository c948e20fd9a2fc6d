#include "layer/estimator_worker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <optional>

#include "estimator/estimator.h"
#include "estimator/mode_switch.h"
#include "estimator/model_file.h"
#include "layer/live_view.h"
#include "layer/log.h"
#include "layer/platform.h"

namespace intentbody::layer {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;

bool to_snapshot(const BodyFrame& f, EstimatorWorker::Snapshot* out) {
    if (!f.valid || f.joint_count != kNumAvatarJoints) return false;
    out->t = f.t;
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        const Vector3f& p = f.positions[j];
        const Quaternionf q = f.orientations[j].normalized();
        if (!p.allFinite() || !q.coeffs().allFinite()) return false;
        for (int c = 0; c < 3; ++c) out->p[j][c] = p[c];
        out->q[j][0] = q.x();
        out->q[j][1] = q.y();
        out->q[j][2] = q.z();
        out->q[j][3] = q.w();
    }
    return true;
}

// The user's adaptation file, polled while the worker runs (WorkerOptions::adaptation_path).
class AdaptationWatch {
public:
    AdaptationWatch(std::string path, const Model& base, double poll_s)
        : path_(std::move(path)), base_(base), poll_s_(poll_s) {}
    // Applies a new, changed or removed file to `est`; true when its weights changed. Checks the
    // file at most every poll_s unless `now_please`. Never throws (a bad file is logged once).
    bool poll(Estimator& est, bool now_please) {
        if (path_.empty()) return false;
        const auto now = std::chrono::steady_clock::now();
        if (!now_please && now < next_) return false;
        next_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(poll_s_));
        const std::optional<platform::FileStamp> stamp = platform::file_stamp(path_);
        if (stamp == seen_ && !now_please) return false;
        seen_ = stamp;
        if (!stamp) {
            if (now_please) IB_INFO("body tracking: no adaptation at '%s' yet: the model's own weights run", path_.c_str());
            if (!applied_) return false;
            est.set_adapted_weights(base_.weights);
            applied_ = false;
            IB_INFO("body tracking: adaptation '%s' removed: back to the model's own weights", path_.c_str());
            return true;
        }
        try {
            const Adaptation a = load_adaptation(path_, base_);
            est.set_adapted_weights(a.weights);
            applied_ = true;
            IB_INFO("body tracking: adaptation '%s' applied (%s)", path_.c_str(), a.about_json.substr(0, 300).c_str());
            return true;
        } catch (const std::exception& e) {
            IB_ERROR("body tracking: adaptation not applied, %s: %s", applied_ ? "the previous one stays" : "the model's own weights run",
                     e.what());
        }
        return false;
    }

private:
    std::string path_;
    AdaptationBase base_;
    double poll_s_;
    std::chrono::steady_clock::time_point next_{};
    std::optional<platform::FileStamp> seen_;
    bool applied_ = false;
};

// The live view's sender (layer/live_view.h): one datagram per published body, never blocking.
class LiveSender {
public:
    LiveSender(unsigned short port, const std::string& app) : port_(port) {
        if (!port_) return;
        socket_ = platform::udp_open();
        if (socket_ < 0) {
            IB_WARN("live view: no UDP socket; bodies are not sent");
            return;
        }
        packet_.pid = uint32_t(platform::process_id());
        for (size_t i = 0; i + 1 < sizeof packet_.app && i < app.size(); ++i) packet_.app[i] = app[i];
        IB_INFO("live view: sending bodies to 127.0.0.1:%u (intentbody view --live)", unsigned(port_));
    }
    ~LiveSender() { platform::udp_close(socket_); }
    LiveSender(const LiveSender&) = delete;
    LiveSender& operator=(const LiveSender&) = delete;

    void send(const EstimatorWorker::Snapshot& body, const TrackingSample& input, bool seated) {
        if (socket_ < 0) return;
        ++packet_.seq;
        packet_.t = body.t;
        packet_.sent_unix_s =
            std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
        packet_.seated = seated ? 1 : 0;
        packet_.flags = uint8_t(input.flags);
        std::memcpy(packet_.p, body.p, sizeof packet_.p);
        std::memcpy(packet_.q, body.q, sizeof packet_.q);
        const Pose* parts[3] = {&input.head, &input.left, &input.right};
        for (int k = 0; k < 3; ++k) {
            for (int c = 0; c < 3; ++c) packet_.tracked[k][c] = parts[k]->position[c];
            const Eigen::Quaternionf& q = parts[k]->orientation;
            packet_.tracked_q[k][0] = q.x(), packet_.tracked_q[k][1] = q.y(), packet_.tracked_q[k][2] = q.z(), packet_.tracked_q[k][3] = q.w();
        }
        packet_.tracked_t = input.t;
        platform::udp_send_loopback(socket_, port_, &packet_, sizeof packet_);  // nobody listening: dropped
    }

private:
    unsigned short port_;
    int socket_ = -1;
    LivePacket packet_;
};

Quaternionf quat_of(const float* q) { return Quaternionf(q[3], q[0], q[1], q[2]); }
// Slerp that also extrapolates (alpha > 1) along the same rotation.
Quaternionf slerp_ext(const Quaternionf& a, Quaternionf b, float alpha) {
    if (a.dot(b) < 0.f) b.coeffs() = -b.coeffs();
    if (alpha <= 1.f) return a.slerp(alpha, b);
    const Eigen::AngleAxisf delta(b * a.conjugate());
    return (Quaternionf(Eigen::AngleAxisf(delta.angle() * alpha, delta.axis())) * a).normalized();
}

Skeleton initial_skeleton(float user_height_m) {
    const Skeleton& d = default_skeleton();
    return user_height_m > 0.f ? d.scaled_to_height(user_height_m) : d;
}

}  // namespace

EstimatorWorker::EstimatorWorker(const TrackingBuffer& input, WorkerOptions options)
    : input_(input), opt_(std::move(options)) {
    publish_rig(initial_skeleton(opt_.estimator.user_height_m));
    thread_ = std::thread([this] { run(); });
}

EstimatorWorker::~EstimatorWorker() {
    stop_.store(true);
    input_.wake_readers();  // after stop_: a worker that read the signal before this wakes, one after it sees stop_
    if (thread_.joinable()) thread_.join();
}

// Called by the constructor, then by the worker thread when the model loads and at most once more
// when the estimator measures the user's height (auto_height).
void EstimatorWorker::publish_rig(const Skeleton& avatar) {
    const BodyRig* current = rig_.load(std::memory_order_relaxed);
    const uint32_t generation = current ? current->generation + 1 : 1;
    if (generation > kMaxRigs) return;  // cannot happen: the model loads once, the height is measured once
    rigs_[generation - 1] = std::make_unique<BodyRig>(avatar, generation);
    by_generation_[generation - 1].store(rigs_[generation - 1].get(), std::memory_order_release);
    rig_.store(rigs_[generation - 1].get(), std::memory_order_release);
}

void EstimatorWorker::publish(const Snapshot& s, uint32_t flags) {
    Published p;
    read_published(&p);  // single writer: this is our own last state
    if (p.count > 0) p.older = p.newer;
    p.newer = s;
    p.count = p.count < 2 ? p.count + 1 : 2;
    p.flags = flags;
    published_.write(p, frames_.load(std::memory_order_relaxed));
    frames_.fetch_add(1, std::memory_order_relaxed);
}

bool EstimatorWorker::read_published(Published* out) const {
    uint64_t version = 0;
    for (int attempt = 0; attempt < 1000; ++attempt)
        if (published_.try_read(out, &version)) return true;
    *out = Published{};  // the writer never holds the lock this long; treat as "no frame"
    return false;
}

bool EstimatorWorker::locate(double t, AvatarPose* out) const {
    // Deterministic: wait for the worker to read the input so far (not for a model still loading).
    if (opt_.wait_for_input_s > 0.0 && status() == Status::kActive && !wait_until_idle(opt_.wait_for_input_s)) {
        static LogLimiter late_log(3);
        IB_LOG_LIMITED(late_log, LogLevel::Warn,
                       "body tracking (deterministic): the estimator did not read the input within %.0f ms; "
                       "this locate serves the estimate it has",
                       opt_.wait_for_input_s * 1e3);
    }
    Published pub;
    out->active = false;
    out->confidence = 0.f;
    out->input_flags = last_flags_.load(std::memory_order_relaxed);
    if (!read_published(&pub) || pub.count == 0) return false;
    const Snapshot& b = pub.newer;
    const Snapshot& a = pub.count > 1 ? pub.older : pub.newer;
    const double span = b.t - a.t;
    double alpha = 1.0, represented = b.t;
    float confidence = 1.f;
    if (span > 1e-6) {
        const double max_alpha = 1.0 + opt_.max_extrapolation_s / span;
        alpha = (t - a.t) / span;
        if (!(alpha >= 0.0)) alpha = 0.0;  // older than both frames: hold the older one (also NaN)
        if (alpha > max_alpha) alpha = max_alpha;
        represented = a.t + alpha * span;
        if (alpha > 1.0) confidence = 1.f - 0.5f * float((alpha - 1.0) / (max_alpha - 1.0));
    }
    // Rigid in between and beyond: orientations slerped, the root's position lerped, every other
    // joint placed from its parent by the bone as the frames hold it in the parent's frame (so a
    // bone keeps its length; lerping each joint apart shortens a bone that turns and stretches it
    // past the newest frame). Exactly the frames at alpha 0 and 1.
    const float al = float(alpha), al01 = std::clamp(al, 0.f, 1.f);
    const std::vector<int>& parents = rig().avatar.parents;
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        const Vector3f pa(a.p[j][0], a.p[j][1], a.p[j][2]), pb(b.p[j][0], b.p[j][1], b.p[j][2]);
        const Quaternionf qa = quat_of(a.q[j]), qb = quat_of(b.q[j]);
        out->q[j] = slerp_ext(qa, qb, al);
        const int pj = j < int(parents.size()) ? parents[size_t(j)] : -1;
        if (pj < 0 || pj >= j) {
            out->p[j] = pa + al * (pb - pa);
            continue;
        }
        const Vector3f ppa(a.p[pj][0], a.p[pj][1], a.p[pj][2]), ppb(b.p[pj][0], b.p[pj][1], b.p[pj][2]);
        const Vector3f la = quat_of(a.q[pj]).conjugate() * (pa - ppa), lb = quat_of(b.q[pj]).conjugate() * (pb - ppb);
        out->p[j] = out->p[pj] + out->q[pj] * (la + al01 * (lb - la));
    }
    const uint32_t flags = out->input_flags;
    const double last_input = last_input_t_.load(std::memory_order_relaxed);
    if ((flags & (kLeftValid | kRightValid)) != (kLeftValid | kRightValid)) confidence *= 0.5f;
    out->time = (t >= a.t && t <= represented) ? t : represented;
    out->frame_time = b.t;
    out->confidence = confidence;
    // The newest input counts too, not only what the worker has read: a head lost a moment ago
    // makes the body inactive at once, also while the worker is behind (a busy machine). A newest
    // sample overwritten while it was read leaves the decision to the read input.
    TrackingSample newest;
    const bool head_now = !input_.latest(&newest) || (newest.flags & kHeadValid);
    out->active = (flags & kHeadValid) && head_now && t - last_input < opt_.stale_after_s;
    if (!out->active) out->confidence = 0.f;
    return true;
}

bool EstimatorWorker::wait_until_idle(double timeout_s) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
        const Status s = status();
        if (s == Status::kInactive) return true;
        if (s == Status::kActive && consumed_.load(std::memory_order_acquire) >= input_.count()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

void EstimatorWorker::run() {
    platform::set_current_thread_name("ib-estimator");
    std::unique_ptr<Estimator> fixed;             // mode seated-intent or standing-direct
    std::unique_ptr<AutoModeEstimator> automode;  // mode auto
    std::optional<AdaptationWatch> adaptation;
    int hidden = 0;
    const std::string models = opt_.auto_mode ? opt_.model_path + "' and '" + opt_.standing_model_path : opt_.model_path;
    try {
        auto load = [](const std::function<Model()>& source, const std::string& path, const char* key) {
            if (source) return source();
            if (path.empty()) throw std::runtime_error(std::string("no model configured (config key \"") + key + "\")");
            return load_model(path);
        };
        Model model = load(opt_.model_source, opt_.model_path, opt_.auto_mode ? "seated_model" : "model");
        EstimatorOptions eo = opt_.estimator;
        eo.smoothing = std::min(eo.smoothing, 1.f);
        hidden = model.pose.hidden_size();
        adaptation.emplace(opt_.adaptation_path, model, opt_.adaptation_poll_s);  // in auto mode: of the seated model
        if (opt_.auto_mode)
            automode = std::make_unique<AutoModeEstimator>(
                std::move(model), load(opt_.standing_model_source, opt_.standing_model_path, "standing_model"), eo);
        else
            fixed = std::make_unique<Estimator>(std::move(model), eo);
    } catch (const std::exception& e) {
        IB_ERROR("body tracking inactive: cannot load the model '%s': %s", models.c_str(), e.what());
        status_.store(Status::kInactive, std::memory_order_release);
        return;
    } catch (...) {
        IB_ERROR("body tracking inactive: cannot load the model '%s' (unknown error)", models.c_str());
        status_.store(Status::kInactive, std::memory_order_release);
        return;
    }
    Estimator& adapted = automode ? automode->estimator(true) : *fixed;
    // Nothing may escape this thread: an exception leaving a std::thread function terminates the
    // app. Whatever is thrown (the estimator says it never throws; bad_alloc of a new rig can), the
    // body goes inactive with one log line and the thread ends; locate() keeps answering.
    try {
        const Skeleton& avatar = automode ? automode->skeleton() : fixed->skeleton();
        if (!same_skeleton(avatar, rig().avatar)) publish_rig(avatar);
        IB_INFO("body tracking: model '%s' loaded (%d hidden units, %.0f Hz, %s, %s weights, %s kernels of this CPU's %s)",
                models.c_str(), hidden, adapted.frame_rate_hz(),
                opt_.auto_mode ? "auto: seated-intent or standing-direct" : opt_.estimator.seated ? "seated-intent" : "standing-direct",
                storage_name(opt_.estimator.storage), kernel_name(adapted.kernels()), kernel_name(cpu_kernel_level()));
        if (adaptation->poll(adapted, true)) adaptation_changes_.fetch_add(1, std::memory_order_relaxed);
        status_.store(Status::kActive, std::memory_order_release);
        int mode_logged = -1;  // auto mode: the mode last logged (0 standing, 1 seated)
        const Estimator& standing = automode ? automode->estimator(false) : *fixed;
        uint32_t rescaled = standing.skeleton_changes();  // auto_height: the avatar's size changes seen
        LiveSender live(opt_.live_port, opt_.live_app);

        LogLimiter skip_log(3);
        uint64_t cursor = input_.count() > TrackingBuffer::kCapacity ? input_.count() - TrackingBuffer::kCapacity / 2 : 0;
        BodyFrame frame;
        Snapshot snap;
        for (;;) {
            const uint32_t seen = input_.signal();  // before stop_ and count(): see ~EstimatorWorker
            if (stop_.load()) break;
            if (adaptation->poll(adapted, false)) adaptation_changes_.fetch_add(1, std::memory_order_relaxed);
            const uint64_t n = input_.count();
            if (cursor >= n) {
                input_.wait(seen);  // until the next sample (or the stop)
                continue;
            }
            // Behind (the machine was busy) or overwritten: jump to the newest input instead of queueing.
            TrackingSample first, last;
            if (opt_.wait_for_input_s > 0.0) {
                // Deterministic: nothing skipped (the input overwritten meanwhile aside).
            } else if (n - cursor > TrackingBuffer::kCapacity / 2 ||
                (input_.read(cursor, &first) && input_.latest(&last) && last.t - first.t > opt_.max_backlog_s)) {
                const uint64_t keep = std::min<uint64_t>(n - cursor, 4);
                skipped_.fetch_add(n - keep - cursor, std::memory_order_relaxed);
                IB_LOG_LIMITED(skip_log, LogLevel::Warn, "body tracking: estimator behind, skipped %llu input samples",
                               static_cast<unsigned long long>(n - keep - cursor));
                cursor = n - keep;
            }
            for (; cursor < n; ++cursor) {
                TrackingSample s;
                if (!input_.read(cursor, &s)) continue;  // overwritten meanwhile: skip it
                if (s.t < last_input_t_.load(std::memory_order_relaxed)) {
                    // The layer's input went back in time: the runtime's clock restarted (frame.cpp).
                    // The estimator starts over on the new clock; the frames of the old one go.
                    if (automode) automode->reset();
                    else fixed->reset();
                    published_.write(Published{}, frames_.load(std::memory_order_relaxed));
                }
                last_flags_.store(s.flags, std::memory_order_relaxed);
                last_input_t_.store(s.t, std::memory_order_relaxed);
                const bool produced = automode ? automode->push(s, &frame) : fixed->push(s, &frame);
                if (produced && to_snapshot(frame, &snap)) {
                    publish(snap, s.flags);
                    live.send(snap, s, automode ? automode->seated() : opt_.estimator.seated);
                }
                if (standing.skeleton_changes() != rescaled) {
                    rescaled = standing.skeleton_changes();
                    publish_rig(standing.skeleton());
                    IB_INFO("body tracking: the user's height measured from the headset while standing: %.2f m; "
                            "the avatar has it from now on (a number in the config's \"user_height_m\" fixes it)",
                            standing.user_height_m());
                }
                if (automode && automode->detector().decided() && int(automode->seated()) != mode_logged) {
                    mode_logged = int(automode->seated());
                    IB_INFO("body tracking: the user %s: %s", mode_logged ? "sits" : "stands",
                            mode_logged ? "seated-intent" : "standing-direct");
                }
            }
            consumed_.store(cursor, std::memory_order_release);
        }
    } catch (const std::exception& e) {
        IB_ERROR("body tracking inactive: the estimator failed: %s", e.what());
        status_.store(Status::kInactive, std::memory_order_release);
    } catch (...) {
        IB_ERROR("body tracking inactive: the estimator failed (unknown error)");
        status_.store(Status::kInactive, std::memory_order_release);
    }
}

}  // namespace intentbody::layer
