// The streaming estimator: app-rate tracking samples in, full-body frames out at the model rate.
//   resampler -> features -> pose network -> decode rotations -> root network (on the predicted
//   pose vector) -> accumulate the root -> forward kinematics, scaled to the user -> smoothing ->
//   fitting to the tracked head (standing direct), the floor (foot lock) and the tracked hands
//   (standing direct); body_fit.h.
// The layer's worker and the evaluator both drive exactly this class.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <cstdint>
#include <vector>

#include "estimator/body_fit.h"
#include "estimator/features.h"
#include "estimator/height_estimate.h"
#include "estimator/ik_body.h"
#include "estimator/model.h"
#include "estimator/network.h"
#include "estimator/resampler.h"
#include "estimator/skeleton.h"

namespace intentbody {

// The user height the layer assumes until one is configured or measured (layer/config.h).
inline constexpr float kDefaultUserHeightM = 1.70f;

// Output smoothing by mode (EstimatorOptions::smoothing = kModeSmoothing, the default): the seated
// intent body is smoothed more than the standing one, whose hands are on the controllers and whose
// head is on the headset (docs/results.md, "Seated smoothing"). The seated smoother's cutoff also
// rises faster with speed (kSeatedSmoothingBeta; body_fit.h BodySmoother), so a moving body lags
// less while a still one is smoothed more ("The seated smoother's speed coefficient").
inline constexpr float kModeSmoothing = -1.f;
inline constexpr float kSeatedSmoothing = 0.9f, kStandingSmoothing = 0.5f;
inline constexpr float kSeatedSmoothingBeta = 4.f, kStandingSmoothingBeta = kSmoothingBeta;

struct EstimatorOptions {
    float user_height_m = 0.f;  // 0: use the model's skeleton as is; else scale skeleton and root motion
    // The height of the person whose head and hands are tracked, for a model with input_scale
    // "user_height" (model.h); 0: user_height_m. Only an evaluation of a seated operator
    // expressing someone else's motion needs it to differ: in the layer the user is both.
    float input_height_m = 0.f;
    // Standing direct only: the user's height is measured from the headset while they stand
    // (height_estimate.h), starting from user_height_m, and the avatar is rescaled to it once,
    // after 1.5 s of a level, slow head (skeleton_changes() counts it). For a user whose height was
    // never measured; the layer's config "user_height_m": "auto".
    bool auto_height = false;
    // true (seated intent): the avatar starts at the seat and moves only by the root network (a
    // "seat_offset" model places it relative to the seat every frame, so it cannot drift away;
    // a "step" model sums its steps; pose_codec.h).
    // false (standing direct): the avatar's head follows the headset (tracker mounts of skeleton.h),
    // by moving the whole body: fully every frame when head_follow_s = 0, else as a first-order
    // follow with that time constant; heights too when head_follow_vertical; and the wrists are
    // put on the controllers by two-bone IK when hands_follow_controllers.
    bool seated = true;
    float head_follow_s = 0.f;
    bool head_follow_vertical = true;
    bool hands_follow_controllers = true;
    // Standing direct: how far the elbow's side turns from the network's towards the one the
    // controller's orientation implies (body_fit.h reach_hands; 0 = the network's, 1 = the hand's).
    float elbow_from_hand = kElbowFromHand;
    // One-Euro on the output body (body_fit.h BodySmoother); 0 = off, up to 1; kModeSmoothing:
    // the mode's own (smoothing_for below).
    float smoothing = kModeSmoothing;
    bool foot_lock = true;   // feet on the floor stay where they touched it (body_fit.h FootLock; kSeatedFootLock when seated)
    // Standing direct only (ignored when seated): while the user stands still, a foot on the floor
    // is pinned where it is whatever the network's legs do, and steps only when the pelvis moves
    // away from it (ik_body.h FootPlant). The network alone swings a leg of a still user.
    bool still_feet = true;
    // Standing direct only: while the head is still, the pelvis, spine and legs move toward the IK
    // peer's (ik_body.h IkBody: the pelvis hung below the head, the feet under the hips) by up to
    // this share (0 = off, 1 = all the way; ik_body.h StillShare and blend_toward): a network that
    // answers an arm reaching down with a lunge leaves a still user's hips where they are.
    float still_body = 1.f;
    // int8: a quarter of the bytes for <= 0.004 cm MPJPE on the shipped models (docs/performance.md).
    WeightStorage storage = WeightStorage::kInt8;
    // The networks' vector kernels: kAuto = the best the CPU runs (INTENTBODY_KERNELS lowers it);
    // a level picks that one or the CPU's best when it is lower (cpu_kernels.h).
    KernelLevel kernels = KernelLevel::kAuto;
    ResamplerOptions resampler;
};

// The smoothing an estimator with these options runs: EstimatorOptions::smoothing, or the mode's own.
inline float smoothing_for(const EstimatorOptions& o) {
    return o.smoothing >= 0.f ? o.smoothing : (o.seated ? kSeatedSmoothing : kStandingSmoothing);
}

class Estimator {
public:
    // Throws std::invalid_argument when the model's parts do not fit together (feature set vs
    // pose input size, pose output vs skeleton, root input/output sizes, > 25 joints) or the
    // skeleton cannot be scaled to user_height_m (not finite, or a skeleton of no height).
    explicit Estimator(Model model, EstimatorOptions options = {});
    double frame_rate_hz() const { return features_.frame_rate_hz(); }
    // The model's description. Its network weights are released once packed into the networks,
    // so the estimator holds one copy of the weights, not two.
    const ModelMetadata& metadata() const { return model_.meta; }
    const Skeleton& skeleton() const { return skeleton_; }  // scaled to the user
    float user_height_m() const { return skeleton_.height(); }
    // The avatar rescaled to a user `height_m` tall from the next frame on (the recurrent state and
    // the body's place kept). Throws std::invalid_argument as the constructor does for a height it
    // cannot scale to (nothing changed then). Allocates: not for every frame.
    void set_user_height(float height_m);
    // How many times the avatar was rescaled (set_user_height, or auto_height's measurement).
    uint32_t skeleton_changes() const { return skeleton_changes_; }
    size_t weight_bytes() const { return pose_net_.weight_bytes() + root_net_.weight_bytes(); }
    KernelLevel kernels() const { return pose_net_.kernels(); }  // what the networks run, never kAuto
    size_t memory_bytes() const;  // everything the estimator holds, weights included
    void reset();
    // A user's adaptation (model.h AdaptedWeights, model_file.h): the pose network's input
    // normalisation and the two readouts from the next frame on, the recurrent state kept (no
    // restart, no jump). Throws std::invalid_argument for shapes other than the model's or bad
    // values (nothing changed then).
    void set_adapted_weights(const AdaptedWeights& w);
    // Takes one sample at the app's time. Returns true with the newest produced model frame in
    // *out whenever at least one model frame was produced (check its `valid`: see
    // step_model_frame). No allocation (but once, at the frame auto_height rescales the avatar);
    // never throws.
    bool push(const TrackingSample& app_rate_sample, BodyFrame* out);
    // The same, but every model frame the sample produced goes out, oldest first: out[0..n)
    // (capacity kMaxFramesPerPush); returns n. For evaluation, which scores every frame (push()
    // gives only the newest of the frames a late sample catches up on).
    static constexpr int kMaxFramesPerPush = Resampler::kMaxOutputsPerPush;
    int push_all(const TrackingSample& app_rate_sample, BodyFrame* out);
    // One model-rate sample straight into the networks (no resampling); used by push() and by
    // offline evaluation on already resampled data. No allocation. A body that comes out
    // non-finite or beyond kMaxTrackedDistanceM (resampler.h) is returned with valid = false and
    // the recurrent, smoothing and foot state restart, so it cannot stay in the next frames.
    void step_model_frame(const TrackingSample& model_rate_sample, BodyFrame* out);
    // The last pose vector and root vector produced (network units, see pose_codec.h).
    const float* last_pose_vector() const { return pose_out_.data(); }
    const float* last_root_vector() const { return root_out_.data(); }

private:
    int push_frames(const TrackingSample& s, BodyFrame* out, bool every_frame);
    void restart_state();
    Model model_;
    EstimatorOptions opt_;
    Skeleton skeleton_;
    float scale_ = 1.f;
    Resampler resampler_;
    FeatureBuilder features_;
    LstmNetwork pose_net_, root_net_;
    std::vector<float> feat_, pose_out_, root_out_;
    FitJoints fit_;
    BodySmoother smoother_;
    FootLock foot_lock_;
    FootPlant foot_plant_;
    HeadSpeed head_speed_;
    StillShare still_share_;
    std::optional<IkBody> still_peer_;  // standing direct with still_body > 0 (and the joints IkBody needs)
    BodyFrame peer_frame_;
    float standing_head_y_ = 1.f;  // the Head joint's height in the skeleton's rest pose
    HeightEstimate height_;        // auto_height: measured while standing (not forgotten by reset())
    uint32_t skeleton_changes_ = 0;
    std::array<Eigen::Quaternionf, kMaxBodyJoints> local_;
    bool have_root_ = false;
    Eigen::Vector3f hips_ = Eigen::Vector3f::Zero();
    std::array<ResampledSample, Resampler::kMaxOutputsPerPush> resampled_;
};

}  // namespace intentbody
