// The network input: one feature vector per model frame from model-rate tracking samples.
//
// Feature set "paper30" (kPaperFeatureDims = 30), in this order:
//   [0,3)   head 3-axis rotation: axis-angle of the head orientation in the feature frame
//   [3,12)  positions of head, left hand, right hand (x, y, z each) in the feature frame
//   [12,21) their velocities (m/s), [21,30) their accelerations (m/s^2), in the feature frame
// Feature set "paper30+ori" appends [30,42): left then right controller orientation, 6-D
// (rotation.h) in the feature frame. "paper30+ori+seat" appends [42,46) to that: the head's floor
// point relative to the seat-following frame of "body" (x, z, in this feature frame's heading) and
// that frame's heading relative to this one (sin, cos): with feature frame "head", the offsets of a
// lean or a step that the lag-free frame does not show.
//
// Derivatives are causal finite differences over the last three model frames (dt = 1 / rate):
//   v_t = (3 p_t - 4 p_{t-1} + p_{t-2}) / (2 dt)     (second-order backward difference)
//   a_t = (p_t - 2 p_{t-1} + p_{t-2}) / dt^2
// both exact for a constant-acceleration trajectory. They are taken on room-frame positions and
// then rotated into the feature frame, so the slow motion of the frame itself adds no velocity.
// After reset() the history is filled with the first sample (zero velocity and acceleration).
//
// Feature frame "body" (default): a frame that follows the user's seat, not the instantaneous
// head. Origin = the head position projected on the floor (y = 0), yaw = the head's heading,
// both low-pass filtered with time constant kSeatTimeConstantS (yaw unwrapped), starting at the
// first sample after reset(). Positions are p_body = R_y(-yaw) (p_room - origin); heights stay
// absolute (floor y = 0), so sitting vs standing shows; leaning and turning the head show up as
// offsets because the frame follows only slowly (the yaw the less the more the head looks up or
// down, where its heading is ill-defined). Feature frame "head": the same frame without the lag
// (origin = the head's floor point every frame, yaw = its heading, weighted the same way), for a user who walks:
// the hands and the head's tilt are then relative to the head wherever it goes. Feature frame
// "room": the raw base-space values of the paper (no origin or yaw removed).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimator/model.h"
#include "estimator/tracking.h"

namespace intentbody {

inline constexpr int kPaperFeatureDims = 30;
inline constexpr int kPaperOriFeatureDims = 42;
inline constexpr int kPaperOriSeatFeatureDims = 46;
// The feature sets by name, one table for parsing, checking and error messages.
struct FeatureSetInfo {
    const char* name;
    int dims;
};
inline constexpr FeatureSetInfo kFeatureSets[] = {
    {"paper30", kPaperFeatureDims}, {"paper30+ori", kPaperOriFeatureDims}, {"paper30+ori+seat", kPaperOriSeatFeatureDims}};
// "\"paper30\", \"paper30+ori\" or \"paper30+ori+seat\"": what a feature_set field expects.
std::string feature_set_choices();
inline constexpr double kSeatTimeConstantS = 4.0;

// Dimensions of a feature set ("paper30" -> 30, "paper30+ori" -> 42, "paper30+ori+seat" -> 46);
// -1 when unknown.
int feature_dims(const std::string& feature_set);

// Where the body-relative frame is at one model frame (room = base space).
struct SeatFrame {
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // on the floor (y = 0)
    float yaw = 0.f;                                   // heading, radians about +Y (rotation.h heading_of)
    Eigen::Vector3f to_body(const Eigen::Vector3f& p_room) const;
};

class FeatureBuilder {
public:
    // Throws std::invalid_argument for an unknown feature set or a non-positive frame rate.
    // person_scale: the tracked person's height over the model skeleton's; a model with
    // input_scale "user_height" sees every length feature divided by it (model.h), others ignore it.
    explicit FeatureBuilder(const ModelMetadata& meta, float person_scale = 1.f);
    int dims() const { return dims_; }
    double frame_rate_hz() const { return rate_; }
    // The tracked person's scale from the next push() on (as the constructor's; throws the same).
    void set_person_scale(float person_scale);
    void reset();
    // One model-rate sample in, dims() floats out. No allocation; never writes NaN.
    void push(const TrackingSample& model_rate_sample, float* out_features);
    // The body frame used for the last push() (identity frame for feature_frame "room").
    const SeatFrame& seat_frame() const { return seat_; }

private:
    int dims_;
    double rate_;
    float seat_alpha_;  // share of the way the seat-following frame moves per model frame
    bool scaled_;           // input_scale "user_height"
    float inv_scale_ = 1.f;  // what length features are multiplied by (1 / person_scale, or 1)
    FeatureFrame frame_;
    bool started_ = false;
    Eigen::Vector3f hist_[3][3];  // [point][age 0..2] room positions
    SeatFrame seat_;  // the feature frame
    SeatFrame slow_;  // the seat-following frame of "body", kept for every frame ("+seat" features)
};

// Whole recording -> [T x dims] row-major features at the model rate (resampled as the
// estimator does, a gap that resets the estimator also resets the feature history).
// Optional outputs per model frame: its time and the seat frame used (in the room's metres
// whatever the person_scale).
std::vector<float> features_for_recording(const ModelMetadata& meta, const std::vector<TrackingSample>& samples,
                                          std::vector<double>* out_times = nullptr,
                                          std::vector<SeatFrame>* out_frames = nullptr, float person_scale = 1.f);

}  // namespace intentbody
