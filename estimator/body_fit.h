// What the estimator does to a body after forward kinematics, so the layer and the evaluator see
// the same body: smoothing it (One-Euro), fitting it to the tracked points (standing-direct: the
// avatar's head under the headset, its wrists on the controllers) and to the floor (planted feet
// stay put). All in the input samples'
// world (base space); tracker mounts as in skeleton.h. No allocation anywhere here.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "estimator/skeleton.h"
#include "estimator/tracking.h"

namespace intentbody {

inline constexpr int kMaxBodyJoints = 25;

// One estimated body. World = the base space of the input samples (metres, +Y up, floor y = 0).
struct BodyFrame {
    double t = 0.0;  // model-grid time, same clock as the input samples
    bool valid = false;
    int joint_count = 0;
    std::array<Eigen::Vector3f, kMaxBodyJoints> positions;
    std::array<Eigen::Quaternionf, kMaxBodyJoints> orientations;  // world orientations
};

// The joints fitting needs, looked up by name in the estimator's skeleton (-1 when absent: that
// fit is skipped).
struct FitJoints {
    int head = -1;
    int head_top = -1;  // HeadTop_End, when it is the head's child: carried with the head
    int arm[2] = {-1, -1}, forearm[2] = {-1, -1}, hand[2] = {-1, -1};  // [0] left, [1] right
    int shoulder[2] = {-1, -1};  // the clavicle (Left/RightShoulder), when it is the arm's parent
    int up_leg[2] = {-1, -1}, leg[2] = {-1, -1}, foot[2] = {-1, -1}, toe[2] = {-1, -1};
    int toe_end[2] = {-1, -1};  // optional
    // Each forearm's direction (elbow to wrist) at rest, unit: the hand joint's rest offset.
    Eigen::Vector3f forearm_rest[2] = {Eigen::Vector3f::UnitX(), -Eigen::Vector3f::UnitX()};
    explicit FitJoints(const Skeleton& s);
};

// Where the avatar's Head joint must be for the tracked headset (hmd_offset() scaled by `scale`).
Eigen::Vector3f head_joint_target(const Pose& hmd, float scale);
// Where a wrist must be for its tracked controller (grip_offset() scaled by `scale`).
Eigen::Vector3f wrist_target(const Pose& controller, bool left, float scale);

// Moves every joint by the offset that puts the Head joint on head_joint_target, by `amount` in
// [0, 1] of the way (1 = exactly). vertical = false keeps the heights (the body stays on its feet).
// Returns the offset applied (zero when the head is not valid or the result would not be finite).
Eigen::Vector3f anchor_head(const TrackingSample& in, float scale, float amount, bool vertical, const FitJoints& j,
                            BodyFrame* body);

// The Head joint takes the headset's orientation (the headset's frame is the head's: skeleton.h
// hmd_offset), turning head_top with it about the Head joint; nothing else moves. No-op when the
// head is not tracked or its orientation is not a rotation.
void face_headset(const TrackingSample& in, const FitJoints& j, BodyFrame* body);

// Two-bone IK: joint c (child of b, child of a) onto `target`, keeping |ab| and |bc|; the knee or
// elbow b bends towards `bend` (any vector; its part orthogonal to the line a-target is used; when
// that part vanishes, the current b's). Out of reach the chain straightens towards the target.
// Returns false (nothing written) for degenerate input.
struct TwoBoneResult {
    Eigen::Vector3f b, c;
    Eigen::Quaternionf upper, lower;  // rotations applied to the bones ab and bc (world, left-multiplied)
};
bool two_bone_ik(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                 const Eigen::Vector3f& target, const Eigen::Vector3f& bend, TwoBoneResult* out);
// The bend for a leg's IK: the thigh as the estimate has it plus 5 cm (scaled) of the hips' forward
// direction, so a knee the estimate put on the hip-ankle line (a straight leg, or one folded flat
// under low hips) still bends forward instead of flipping sideways from one frame to the next.
Eigen::Vector3f knee_bend(const BodyFrame& body, int hip, int knee, float scale);

// Two-bone IK on each arm with a valid controller: the wrist onto wrist_target, keeping the bone
// lengths. The elbow's side: the plane the estimator chose, turned by `elbow_from_hand` (0-1) of
// the way towards the one the controller's orientation implies (the forearm continuing the hand as
// at rest, a wrist that does not bend; kElbowFromHand; docs/body-tracking.md "Head and hands"). Out of reach,
// the clavicle first turns the shoulder towards it (at most about 26 degrees), then the arm
// straightens towards it. The hand takes the controller's orientation.
inline constexpr float kElbowFromHand = 1.f;
void reach_hands(const TrackingSample& in, float scale, const FitJoints& j, float elbow_from_hand, BodyFrame* body);

// Keeps feet that touch the floor where they touched it (no foot skating). A foot is in contact
// while its toe joint is below contact_height_m and moves slower than contact_speed_m_s; then the
// toe's horizontal position is pinned and two-bone IK on the leg (thigh, shin) moves the ankle by
// the same horizontal offset, the foot keeping its orientation. A pin is let go when contact ends or
// the leg would have to stretch more than release_m, easing out over release_s. The defaults are
// standing direct's; seated intent has its own (kSeatedFootLock below).
class FootLock {
public:
    struct Options {
        float contact_height_m = 0.05f, contact_speed_m_s = 0.25f, release_m = 0.12f, release_s = 0.2f;
    };
    FootLock() = default;
    explicit FootLock(Options o) : opt_(o) {}
    void reset();
    void apply(const FitJoints& j, float scale, float dt, BodyFrame* body);

private:
    Options opt_;
    struct Foot {
        bool pinned = false;
        float weight = 0.f;                                 // 1 pinned, easing to 0 after release
        Eigen::Vector3f pin = Eigen::Vector3f::Zero();      // pinned toe position (x, z used)
        Eigen::Vector3f offset = Eigen::Vector3f::Zero();   // last horizontal correction, for easing out
        Eigen::Vector3f prev_toe = Eigen::Vector3f::Zero(); // estimated toe, previous frame
        bool have_prev = false;
    } feet_[2];
};

// Seated intent's foot lock: a foot pinned up to 0.4 m/s and let go only beyond 20 cm, easing out
// over 0.3 s. The seated avatar's feet are the network's alone (no tracked point, no still feet),
// and its foot sliding on real motion was 2.4x the truth's with the standing defaults; this makes
// it 1.3x and costs nothing (docs/results.md, "The seated foot lock"). Standing, it costs up to
// 0.15 cm, so that mode keeps the defaults.
inline constexpr FootLock::Options kSeatedFootLock{0.05f, 0.4f, 0.2f, 0.3f};

// One-Euro filter (Casiez et al. 2012) on up to kMaxChannels scalars that share their parameters
// and time step (a body's coordinates): per channel a low-pass whose cutoff rises with that
// channel's speed, so slow motion is smoothed and fast motion is not lagged. Laid out channel by
// channel in arrays so the loop runs in vector registers (docs/performance.md).
class OneEuroChannels {
public:
    static constexpr int kMaxChannels = 4 * kMaxBodyJoints;
    void configure(float min_cutoff_hz, float beta, float d_cutoff_hz);
    void reset() { started_ = false; }
    // Filters x[0, n) in place; n at most kMaxChannels and the same from one reset to the next.
    // The first call after a reset (or a dt that is not positive) passes x through and starts there.
    void filter(float* x, int n, float dt);

private:
    float min_cutoff_ = 1.f, beta_ = 0.f, d_cutoff_ = 1.f;
    bool started_ = false;
    std::array<float, kMaxChannels> x_{}, dx_{};
};

// One-Euro on a whole body, two stages in a row: 3 channels per joint position, 4 per orientation
// (sign-aligned to the previous output, renormalised). Strength s in (0, 1] maps to each stage's
// minimum cutoff 24 Hz * 0.05^s (s = 0.5: 5.4 Hz, s = 1: 1.2 Hz); the cutoff rises by `beta` Hz
// per m/s (per unit/s of a quaternion coefficient) of the channel's speed; s <= 0: off. Two stages
// at three times the cutoff of one lag the motion less and damp frame-to-frame noise more (it falls
// off as frequency squared): docs/results.md, "Smoothing". Each mode has its own s and beta
// (estimator.h kSeatedSmoothing).
inline constexpr float kSmoothingBeta = 0.5f;
class BodySmoother {
public:
    explicit BodySmoother(float strength = 0.f, float beta = kSmoothingBeta);
    bool enabled() const { return enabled_; }
    void reset();
    void apply(BodyFrame* body, float dt);

private:
    bool enabled_ = false;
    static constexpr int kStages = 2;
    std::array<OneEuroChannels, kStages> p_, q_;
    std::array<Eigen::Quaternionf, kMaxBodyJoints> prev_q_;
    bool have_prev_ = false;
};

}  // namespace intentbody
