// A body built as VR IK rigs build it (Final IK's VRIK and the usual engine rigs), from the head
// and the two controllers alone: the IK peer the networks are measured against (`intentbody eval
// --baseline ik`), and the parts the shipped estimator uses to keep planted feet still (FootPlant).
//  - Spine and pelvis from the head: the body faces the head's heading; the spine and neck take a
//    share of the head's tilt and the pelvis hangs below the head at the user's proportions (so it
//    leans and drops with the head).
//  - Arms by two-bone IK to the controllers (body_fit.h reach_hands), from a hanging arm whose
//    elbow points back and down, turned to the side the controller's orientation implies as VRIK
//    turns its elbows by the hand's.
//  - Feet planted as people stand (Stance: a little wider than the hips and behind them); a foot
//    steps only when the pelvis has moved (or turned) away from it: when it is farther than a
//    threshold from its rest spot, it moves there over a fraction of a second with a small lift,
//    one foot at a time. Knees bend forward.
// World = the input samples' base space (floor y = 0). Nothing here allocates after construction.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "estimator/body_fit.h"
#include "estimator/skeleton.h"
#include "estimator/tracking.h"

namespace intentbody {

// Two-bone IK (two_bone_ik, TwoBoneResult): body_fit.h.

// Puts leg k's ankle (FitJoints foot) at `ankle` with world orientation `foot`: two-bone IK on thigh
// and shin (knee bending towards `bend`), the toe chain carried rigidly with the foot. No-op when
// the leg is not in `j` or the IK is degenerate.
void place_foot(const FitJoints& j, int k, const Eigen::Vector3f& ankle, const Eigen::Quaternionf& foot,
                const Eigen::Vector3f& bend, BodyFrame* body);

// One step of a foot: from where it stood to a (possibly moving) destination over `duration_s`,
// eased, with a lift of sin(pi u) * lift_m (smaller for short steps).
struct FootStep {
    bool active = false;
    float u = 0.f;
    Eigen::Vector3f from = Eigen::Vector3f::Zero();
    Eigen::Quaternionf from_q = Eigen::Quaternionf::Identity();
    void start(const Eigen::Vector3f& p, const Eigen::Quaternionf& q);
    // Advances by dt and writes the foot's pose on the way to (to, to_q); returns true when it has
    // arrived (active is then false).
    bool advance(float dt, float duration_s, float lift_m, const Eigen::Vector3f& to, const Eigen::Quaternionf& to_q,
                 Eigen::Vector3f* p, Eigen::Quaternionf* q);
};

struct StepOptions {
    float threshold_m = 0.15f;    // a planted foot steps when this far from where it should be (x scale)
    float angle_rad = 0.7f;       // ... or turned this far from the body's heading (about 40 deg)
    float duration_s = 0.25f;     // a step's duration
    float lift_m = 0.05f;         // lift at mid-step (x scale)
};

// Where a standing person's ankles stand relative to the hip joints above them, beyond the avatar's
// rest pose (whose ankles are straight under the hips), at the 1.75 m avatar's size: outward and
// backward, metres. The default is the people of ../shared/data/mocap (`intentbody bvh check`,
// "stance over all rigs": 178 files with a standing frame, 3.3 cm out, 8.1 cm back). The IK peer
// stands so, and so does a still user's first pin (FootPlant).
struct Stance {
    float out_m = 0.033f, back_m = 0.081f;
    // Leg k's (0 left, 1 right) ankle offset in the body's frame (facing -Z, its left at -X) at `scale`.
    Eigen::Vector3f offset(int k, float scale) const {
        return Eigen::Vector3f(k == 0 ? -out_m : out_m, 0.f, back_m) * scale;
    }
};

struct IkBodyOptions {
    StepOptions step;
    Stance stance;
    float spine_tilt_share = 0.3f;  // share of the head's tilt (relative to the body's heading) in Spine..Spine2
    float neck_tilt_share = 0.2f;   // ... and in the neck; the head takes the rest
    float heading_follow_s = 0.15f; // the body's heading follows the head's with this time constant
    float step_lead_s = 0.1f;       // a step aims where the hips will be this much later
    float elbow_from_hand = kElbowFromHand;  // reach_hands' elbow side (body_fit.h)
};

class IkBody {
public:
    // `skeleton` is the user's (already scaled); `scale` = the user's size relative to the 1.75 m
    // avatar (for the tracker mounts and the step sizes). Needs the default avatar's joint names
    // (Hips .. Head chain, arms, legs); throws std::invalid_argument naming a missing joint.
    IkBody(const Skeleton& skeleton, float scale, IkBodyOptions options = {});
    void reset();
    // The same body at a new size (Estimator::set_user_height): `skeleton` and `scale` as for the
    // constructor; the heading and the motion kept, the feet moved with the body about
    // `floor_point` (y = 0) and put on the floor. Throws as the constructor does (nothing changed then).
    void rescale(const Skeleton& skeleton, float scale, const Eigen::Vector3f& floor_point);
    // The body for one sample at model rate (dt seconds after the previous). Without a valid head
    // (nor one before) the body is not valid. No allocation.
    void solve(const TrackingSample& sample, float dt, BodyFrame* out);
    const Skeleton& skeleton() const { return skeleton_; }

private:
    Skeleton skeleton_;
    float scale_;
    IkBodyOptions opt_;
    FitJoints fit_;
    std::array<int, kMaxBodyJoints> chain_{};  // Spine .. Neck (the head's ancestors below the Hips), hips-first
    int chain_len_ = 0;
    std::array<Eigen::Quaternionf, kMaxBodyJoints> local_;
    std::array<Eigen::Quaternionf, 2> arm_rest_, forearm_rest_;
    float ankle_rest_y_[2] = {0.f, 0.f};
    bool started_ = false;
    float heading_ = 0.f;
    Eigen::Vector3f last_head_ = Eigen::Vector3f::Zero();
    Eigen::Quaternionf last_head_q_ = Eigen::Quaternionf::Identity();
    Eigen::Vector3f prev_hips_ = Eigen::Vector3f::Zero();
    Eigen::Vector3f hips_velocity_ = Eigen::Vector3f::Zero();
    struct Foot {
        Eigen::Vector3f p = Eigen::Vector3f::Zero();
        Eigen::Quaternionf q = Eigen::Quaternionf::Identity();
        FootStep step;
    } feet_[2];
};

// The tracked head joint's speed over a short window (the head joint, not the headset, so nodding
// is not motion; 3-D: a jump or a squat is not standing still). No allocation.
class HeadSpeed {
public:
    explicit HeadSpeed(float window_s = 0.2f) : window_s_(window_s) {}
    void reset() {
        n_ = at_ = 0;
        speed_ = -1.f;
    }
    // This sample's speed in m/s: 0 on the first tracked sample after a reset or a loss (a user
    // who starts standing counts as still from the first body on), -1 while the head is not
    // tracked (or its pose is garbage).
    float update(const TrackingSample& sample, float scale, float dt);
    float speed() const { return speed_; }                  // update's last result
    const Eigen::Vector3f& head() const { return head_; }  // the head joint of the last tracked sample

private:
    static constexpr int kRing = 32;
    float window_s_;
    float speed_ = -1.f;
    Eigen::Vector3f head_ = Eigen::Vector3f::Zero();
    std::array<Eigen::Vector3f, kRing> ring_{};
    int n_ = 0, at_ = 0;
};

// How far a still user's body moves toward the IK peer's (EstimatorOptions::still_body): the
// share follows the head's speed (full below still_speed_m_s, none above move_speed_m_s, linear
// between) times the head's height (as a share of its standing height: full above stand_ratio,
// none below crouch_ratio: a user who squats, bends or lies down does not stand), changing by at
// most dt / ramp_s per frame; it holds while the head is not tracked (head_speed < 0).
struct StillShare {
    float still_speed_m_s = 0.10f, move_speed_m_s = 0.35f;
    float stand_ratio = 0.98f, crouch_ratio = 0.92f;
    float ramp_s = 0.3f;
    float share = 0.f;
    float update(float head_speed, float head_height_ratio, float dt);
};

// Moves `body`'s pelvis, spine and legs toward `peer`'s (same skeleton) by `share` in [0, 1]: their
// local rotations slerped and the Hips position lerped, the arms (from the clavicles down) and the
// head keeping the body's own local rotations; forward kinematics of `skeleton` after. Both bodies
// must be valid. No allocation.
void blend_toward(const Skeleton& skeleton, const FitJoints& j, const BodyFrame& peer, float share, BodyFrame* body);

// The standing-direct estimator's leg fix (EstimatorOptions::still_feet): while the user stands
// still, a foot that is on the floor is pinned where it is, horizontally and vertically, whatever
// the network's legs do; two-bone leg IK (knee in the network's bend plane) keeps the rest of the
// leg. A pinned foot is let go only when a step is needed: the head moves fast (the user walks or
// jumps), the head moves at all and the pelvis has moved (or turned) away from where it was when
// the foot was pinned, or the hip can no longer reach it (by 2 cm while the head moves; 6 cm while it
// is still, where the network's pelvis rising only straightens the leg); then it steps to the network's foot as the IK peer steps (FootStep), and
// follows the network until the user stands still again. The first pin after a restart stands
// where the IK peer would (the network's first frames put the feet anywhere); once the network has
// run first_check_frames, a first pin farther than first_check_m from the network's foot steps
// there (a user who starts in a wide or staggered stance keeps it; a still user's feet stay).
class FootPlant {
public:
    struct Options {
        float still_speed_m_s = 0.10f;  // the head's speed below which a foot may be pinned
        float move_speed_m_s = 0.35f;   // above which pinned feet step (the user walks or lunges)
        float plant_height_m = 0.08f;   // a foot may be pinned while its ankle is this far above its rest height (x scale)
        StepOptions step{0.15f, 1.0f, 0.25f, 0.03f};  // threshold = how far the pelvis may move; angle = how far it may turn
        int first_check_frames = 5;     // model frames after a restart (1/6 s at 30 Hz)
        float first_check_m = 0.13f;    // horizontal (x scale)
        Stance stance;                  // where the first pin stands
    };
    FootPlant() = default;
    explicit FootPlant(Options o) : opt_(o) {}
    // The user-scaled skeleton's standing ankle heights and where the ankles stand relative to the
    // head. Allocates (once, not per frame).
    void configure(const Skeleton& skeleton, const FitJoints& joints);
    void reset();
    // The avatar was rescaled by `factor` about `floor_point` (y = 0; Estimator::set_user_height),
    // configure() already called with the new skeleton: the pins move with it horizontally and, at
    // the next apply(), to the height a first pin gets (the standing ankle height, or as low as the
    // new legs reach), so a still user's feet stay pinned, on the floor.
    void rescale(float factor, const Eigen::Vector3f& floor_point);
    // After the head anchoring (and the foot lock) of a standing-direct body; `head` has been
    // updated with this sample. `peer` (may be null): the IK peer's body for this sample, where a
    // first pin stands (Estimator: its still-body peer).
    void apply(const TrackingSample& sample, const HeadSpeed& head, const FitJoints& j, float scale, float dt,
               const BodyFrame* peer, BodyFrame* body);
    bool pinned(int foot) const { return feet_[foot].state == State::kPinned; }

private:
    enum class State { kFree, kPinned, kStepping };
    Options opt_;
    int frames_ = 0;  // apply() calls since the last reset, up to first_check_frames
    float ankle_rest_y_[2] = {0.f, 0.f};
    Eigen::Vector3f ankle_from_head_[2] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};  // horizontal, heading 0
    struct Foot {
        State state = State::kFree;
        Eigen::Vector3f pin = Eigen::Vector3f::Zero();
        Eigen::Quaternionf pin_q = Eigen::Quaternionf::Identity();
        Eigen::Vector3f hips_at_pin = Eigen::Vector3f::Zero();
        float heading_at_pin = 0.f;
        bool first = true;         // no pin since the last reset
        bool check_first = false;  // pinned by the first rule, not yet checked against the network
        bool resized = false;      // rescale() moved the pin: its height is set again by the next apply()
        FootStep step;
    } feet_[2];
};

}  // namespace intentbody
