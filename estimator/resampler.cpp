#include "estimator/resampler.h"

#include <algorithm>
#include <cmath>

#include "estimator/rotation.h"

namespace intentbody {
namespace {

bool pose_usable(const Pose& p) {
    return p.position.allFinite() && p.position.cwiseAbs().maxCoeff() <= kMaxTrackedDistanceM &&
           p.orientation.coeffs().allFinite() && p.orientation.squaredNorm() > 1e-6f;
}

// Where a lost hand goes: hanging beside the body, relative to the head's position and heading.
Pose neutral_hand(const Pose& head, int side /* -1 left, +1 right */) {
    const Eigen::Quaternionf yaw = yaw_quat(heading_of(head.orientation));
    Pose p;
    p.position = head.position + yaw * Eigen::Vector3f(0.2f * float(side), -0.6f, -0.1f);
    p.orientation = yaw;
    return p;
}

Pose blend(const Pose& a, const Pose& b, float u) {
    Pose p;
    p.position = a.position + u * (b.position - a.position);
    p.orientation = a.orientation.slerp(u, b.orientation).normalized();
    return p;
}

}  // namespace

Resampler::Resampler(double rate_hz, ResamplerOptions options)
    : rate_(rate_hz > 0 && std::isfinite(rate_hz) ? rate_hz : 30.0), dt_(1.0 / rate_), opt_(options) {
    reset();
}

void Resampler::reset() {
    started_ = false;
    pending_restart_ = true;
    for (int k = 0; k < 3; ++k) {
        last_valid_t_[k] = -1e300;
        last_valid_[k] = Pose{};
    }
    last_valid_[0].position = Eigen::Vector3f(0.f, 1.2f, 0.f);  // a seated head, until one is seen
}

TrackingSample Resampler::sanitize(const TrackingSample& s) {
    static constexpr uint32_t kBits[3] = {kHeadValid, kLeftValid, kRightValid};
    const Pose* in[3] = {&s.head, &s.left, &s.right};
    Pose out[3];
    uint32_t flags = 0;
    for (int k = 0; k < 3; ++k) {
        if ((s.flags & kBits[k]) && pose_usable(*in[k])) {
            out[k] = *in[k];
            out[k].orientation.normalize();
            last_valid_[k] = out[k];
            last_valid_t_[k] = s.t;
            flags |= kBits[k];
        }
    }
    if (!(flags & kHeadValid)) out[0] = last_valid_[0];  // the head is held; a long loss restarts
    for (int k = 1; k < 3; ++k) {
        if (flags & kBits[k]) continue;
        const Pose neutral = neutral_hand(out[0], k == 1 ? -1 : 1);
        const double age = s.t - last_valid_t_[k];
        if (age <= opt_.hold_s) {
            out[k] = last_valid_[k];
        } else {
            const double u = opt_.decay_s > 0 ? std::clamp((age - opt_.hold_s) / opt_.decay_s, 0.0, 1.0) : 1.0;
            const float w = float(u * u * (3.0 - 2.0 * u));  // smoothstep: no velocity jump at either end
            out[k] = last_valid_t_[k] < -1e299 ? neutral : blend(last_valid_[k], neutral, w);
        }
    }
    TrackingSample r;
    r.t = s.t;
    r.head = out[0];
    r.left = out[1];
    r.right = out[2];
    r.flags = flags;
    return r;
}

int Resampler::push(const TrackingSample& app, ResampledSample* out) {
    if (!std::isfinite(app.t) || (started_ && app.t <= prev_.t)) return 0;
    const bool time_gap = started_ && app.t - prev_.t > opt_.reset_after_s;
    const TrackingSample cur = sanitize(app);
    if (!(cur.flags & kHeadValid) && cur.t - last_valid_t_[0] > opt_.reset_after_s) {
        // No head for too long: nothing sensible to estimate; restart when it comes back.
        pending_restart_ = true;
        prev_ = cur;
        started_ = true;
        return 0;
    }
    if (pending_restart_ || time_gap) {
        pending_restart_ = false;
        started_ = true;
        prev_ = cur;
        grid_t0_ = cur.t;
        next_k_ = 1;
        out[0].sample = cur;
        out[0].restart = true;
        return 1;
    }
    int n = 0;
    const double span = cur.t - prev_.t;
    for (double t = grid_t0_ + double(next_k_) * dt_; t <= cur.t; t = grid_t0_ + double(next_k_) * dt_) {
        if (n == kMaxOutputsPerPush) {
            // Too far behind to catch up frame by frame: skip to the grid time after this sample.
            next_k_ = (long long)std::floor((cur.t - grid_t0_) / dt_) + 1;
            break;
        }
        const float u = float(std::clamp((t - prev_.t) / span, 0.0, 1.0));
        TrackingSample& o = out[n].sample;
        o.t = t;
        o.head = blend(prev_.head, cur.head, u);
        o.left = blend(prev_.left, cur.left, u);
        o.right = blend(prev_.right, cur.right, u);
        o.flags = prev_.flags & cur.flags;
        out[n].restart = false;
        ++n;
        ++next_k_;
    }
    prev_ = cur;
    return n;
}

}  // namespace intentbody
