#include "estimator/estimator.h"

#include <cmath>
#include <stdexcept>

#include "estimator/pose_codec.h"

namespace intentbody {
namespace {

Model& checked(Model& m) {
    const int J = m.skeleton.size();
    m.skeleton.validate();
    if (J > kMaxBodyJoints)
        throw std::invalid_argument("skeleton: expected at most " + std::to_string(kMaxBodyJoints) + " joints, found " +
                                    std::to_string(J));
    const int fd = feature_dims(m.meta.feature_set);
    if (m.pose.input_size() != fd)
        throw std::invalid_argument("pose network input: expected " + std::to_string(fd) + " (feature set " +
                                    m.meta.feature_set + "), found " + std::to_string(m.pose.input_size()));
    const int pd = pose_dims(m.meta.rotation, J);
    if (m.pose.output_size() != pd)
        throw std::invalid_argument("pose network output: expected " + std::to_string(pd) + ", found " +
                                    std::to_string(m.pose.output_size()));
    if (m.root.input_size() != pd)
        throw std::invalid_argument("root network input: expected " + std::to_string(pd) + ", found " +
                                    std::to_string(m.root.input_size()));
    if (m.root.output_size() != kRootDims)
        throw std::invalid_argument("root network output: expected 3, found " + std::to_string(m.root.output_size()));
    return m;
}

// The factor from the model's skeleton to the user (1 when user_height_m is not > 0).
float user_scale(const Skeleton& s, float user_height_m, const char* field = "user_height_m") {
    if (!(user_height_m > 0.f)) return 1.f;
    const float h = s.height();
    if (!std::isfinite(user_height_m) || !(h > 0.f) || !std::isfinite(user_height_m / h))
        throw std::invalid_argument(std::string(field) + ": expected a finite height for a skeleton taller than 0, found " +
                                    std::to_string(user_height_m) + " m for a skeleton " + std::to_string(h) +
                                    " m tall");
    return user_height_m / h;
}

}  // namespace

Estimator::Estimator(Model model, EstimatorOptions options)
    : model_(std::move(checked(model))),
      opt_(options),
      skeleton_(model_.skeleton.scaled(user_scale(model_.skeleton, options.user_height_m))),
      scale_(user_scale(model_.skeleton, options.user_height_m)),
      resampler_(model_.meta.frame_rate_hz, options.resampler),
      features_(model_.meta, options.input_height_m > 0.f
                                 ? user_scale(model_.skeleton, options.input_height_m, "input_height_m")
                                 : user_scale(model_.skeleton, options.user_height_m)),
      pose_net_(model_.pose, options.storage, options.kernels),
      root_net_(model_.root, pose_net_.storage(), pose_net_.kernels()),
      feat_(size_t(features_.dims())),
      pose_out_(size_t(pose_net_.output_size())),
      root_out_(size_t(kRootDims)),
      fit_(skeleton_),
      smoother_(smoothing_for(options), options.seated ? kSeatedSmoothingBeta : kStandingSmoothingBeta),
      foot_lock_(options.seated ? kSeatedFootLock : FootLock::Options{}),
      height_(model_.skeleton) {
    foot_plant_.configure(skeleton_, fit_);
    if (!opt_.seated && opt_.still_body > 0.f) {
        try {
            still_peer_.emplace(skeleton_, scale_);
            standing_head_y_ = rest_positions(skeleton_)[size_t(fit_.head)].y();
        } catch (const std::invalid_argument&) {
            // A skeleton without the IK peer's joints: no blending, the network's body as it is.
        }
    }
    model_.pose = NetworkWeights{};  // packed into pose_net_ / root_net_; keep one copy only
    model_.root = NetworkWeights{};
    reset();
}

void Estimator::set_user_height(float height_m) {
    if (!(height_m > 0.f)) throw std::invalid_argument("user_height_m: expected a height > 0, found " + std::to_string(height_m));
    const float s = user_scale(model_.skeleton, height_m);  // throws before anything changes
    Skeleton resized = model_.skeleton.scaled(s);
    // The body grows or shrinks about the head's floor point; what holds the feet keeps holding
    // them, now where the new legs stand (a still user's feet stay pinned, on the floor).
    const Eigen::Vector3f& head = head_speed_.head();
    const Eigen::Vector3f floor_point(head.x(), 0.f, head.z());
    if (still_peer_) still_peer_->rescale(resized, s, floor_point);  // may throw: before anything changed
    const float factor = s / scale_;
    skeleton_ = std::move(resized);
    scale_ = s;
    if (!(opt_.input_height_m > 0.f)) features_.set_person_scale(s);
    foot_plant_.configure(skeleton_, fit_);
    foot_plant_.rescale(factor, floor_point);
    if (still_peer_) standing_head_y_ = rest_positions(skeleton_)[size_t(fit_.head)].y();
    foot_lock_.reset();
    ++skeleton_changes_;
}

size_t Estimator::memory_bytes() const {
    return sizeof(*this) + pose_net_.memory_bytes() + root_net_.memory_bytes() +
           (feat_.size() + pose_out_.size() + root_out_.size()) * sizeof(float) +
           size_t(skeleton_.size() + model_.skeleton.size()) * (sizeof(Eigen::Vector3f) + sizeof(int) + 32);
}

void Estimator::restart_state() {
    features_.reset();
    pose_net_.reset();
    root_net_.reset();
    smoother_.reset();
    foot_lock_.reset();
    foot_plant_.reset();
    head_speed_.reset();
    still_share_.share = 0.f;
    if (still_peer_) still_peer_->reset();
    have_root_ = false;
}

void Estimator::reset() {
    resampler_.reset();
    restart_state();
}

void Estimator::set_adapted_weights(const AdaptedWeights& w) {
    pose_net_.check_input_normalisation(w.pose_in_mean, w.pose_in_std);  // either all change or none
    pose_net_.check_readout(w.pose);
    root_net_.check_readout(w.root);
    pose_net_.set_input_normalisation(w.pose_in_mean, w.pose_in_std);
    pose_net_.set_readout(w.pose);
    root_net_.set_readout(w.root);
}

int Estimator::push_frames(const TrackingSample& s, BodyFrame* out, bool every_frame) {
    const int n = resampler_.push(s, resampled_.data());
    for (int i = 0; i < n; ++i) {
        if (resampled_[size_t(i)].restart) restart_state();
        step_model_frame(resampled_[size_t(i)].sample, every_frame ? out + i : out);
    }
    return n;
}

bool Estimator::push(const TrackingSample& s, BodyFrame* out) { return push_frames(s, out, false) > 0; }

int Estimator::push_all(const TrackingSample& s, BodyFrame* out) { return push_frames(s, out, true); }

void Estimator::step_model_frame(const TrackingSample& s, BodyFrame* out) {
    const int J = skeleton_.size();
    features_.push(s, feat_.data());
    pose_net_.step(feat_.data(), pose_out_.data());
    root_net_.step(pose_out_.data(), root_out_.data());  // root network runs on the *predicted* pose
    decode_pose(model_.meta.rotation, pose_out_.data(), J, local_.data());
    const SeatFrame& seat = features_.seat_frame();
    local_[0] = hips_in_world(local_[0], seat.yaw);
    Eigen::Vector3f step(root_out_[0], root_out_[1], root_out_[2]);
    if (!step.allFinite()) step = Eigen::Vector3f(0.f, hips_.y() / scale_, 0.f);
    step *= scale_;
    const float rate = float(frame_rate_hz());
    auto follow = [rate](float time_constant_s) {  // share of the way per model frame
        return time_constant_s > 0.f ? 1.f - std::exp(-1.f / (rate * time_constant_s)) : 1.f;
    };
    if (model_.meta.root_output == RootOutput::kSeatOffset) {
        hips_ = decode_root_offset(step, seat.origin, seat.yaw);
        have_root_ = true;
    } else if (!have_root_) {
        hips_ = Eigen::Vector3f(seat.origin.x(), step.y(), seat.origin.z());
        have_root_ = true;
    } else {
        hips_ = apply_root_step(hips_, step, seat.yaw);
    }
    out->joint_count = J;
    forward_kinematics(skeleton_, local_.data(), hips_, out->positions.data(), out->orientations.data());
    smoother_.apply(out, 1.f / rate);
    const float head_speed = head_speed_.update(s, scale_, 1.f / rate);  // -1: the head is not tracked
    const bool measured = opt_.auto_height && !opt_.seated && height_.update(s, head_speed, 1.f / rate);
    if (!opt_.seated) hips_ += anchor_head(s, scale_, follow(opt_.head_follow_s), opt_.head_follow_vertical, fit_, out);
    if (still_peer_) {
        // The peer runs every frame (its heading and feet have state); its share follows stillness.
        still_peer_->solve(s, 1.f / rate, &peer_frame_);
        const float height = head_speed_.head().y() / standing_head_y_;  // held while the head is lost
        const float share = opt_.still_body * still_share_.update(head_speed, height, 1.f / rate);
        if (share > 0.f && peer_frame_.valid) {
            blend_toward(skeleton_, fit_, peer_frame_, share, out);
            anchor_head(s, scale_, follow(opt_.head_follow_s), opt_.head_follow_vertical, fit_, out);
        }
    }
    if (opt_.foot_lock) foot_lock_.apply(fit_, scale_, 1.f / rate, out);
    if (!opt_.seated && opt_.still_feet)
        foot_plant_.apply(s, head_speed_, fit_, scale_, 1.f / rate, still_peer_ ? &peer_frame_ : nullptr, out);
    if (!opt_.seated) face_headset(s, fit_, out);
    if (!opt_.seated && opt_.hands_follow_controllers) reach_hands(s, scale_, fit_, opt_.elbow_from_hand, out);
    if (measured && std::abs(height_.height_m() - skeleton_.height()) > 0.005f) {
        try {
            set_user_height(height_.height_m());  // from the next frame on
        } catch (...) {
            // Unreachable: HeightEstimate keeps to 0.5 - 3 m. The avatar keeps its size.
        }
    }
    out->t = s.t;
    out->valid = true;
    for (int j = 0; j < J && out->valid; ++j)
        out->valid = out->positions[size_t(j)].allFinite() &&
                     out->positions[size_t(j)].cwiseAbs().maxCoeff() <= kMaxTrackedDistanceM &&
                     out->orientations[size_t(j)].coeffs().allFinite();
    if (!out->valid) restart_state();  // nothing non-finite may stay in the networks, filters or pins
}

}  // namespace intentbody
