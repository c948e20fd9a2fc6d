// Evaluation of a model exactly as the layer runs it: every clip's input samples, at their own
// (app) times, go through Estimator::push_all (resampler -> features -> pose network -> root network
// on the predicted pose -> FK); each produced body frame is compared with the target at that time,
// placed in the room as the training targets are (train_data.h), with the metrics of metrics.h.
// Aggregates are frame-weighted means over clips: overall, per group (creator / heldout), per
// class label and per operator.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "evaluation/metrics.h"
#include "motion/dataset.h"
#include "estimator/estimator.h"
#include "estimator/model.h"

namespace intentbody {

struct ClipEval;

struct EvalOptions {
    EstimatorOptions estimator;   // `seated` is set per clip (direct mode -> standing)
    // user height = the target skeleton's height (a calibrated user); the input scaled by the tracked
    // person's (dataset.h tracked_height_m) for a model with input_scale "user_height"
    bool scale_to_target = true;
    // With scale_to_target: the heights the estimator is given are the true ones times this (a
    // user whose height was never measured, or measured wrong).
    float height_factor = 1.f;
    // The IK peer instead of the model (estimator/ik_body.h IkBody: spine from the head, arms by
    // two-bone IK, feet planted under the hips): the same input samples resampled to the model's
    // rate, the same user size, placement and metrics; the model's skeleton and rate only.
    bool ik_peer = false;
    // Keep every clip's estimated and true joints (ClipEval::estimate / truth; eval --save).
    bool keep_sequences = false;
    // evaluate() calls this after each clip, with its sequences when kept; the report then keeps
    // the clip's metrics only (a large dataset's frames are not all held at once).
    std::function<void(const DatasetClip&, const ClipEval&)> on_clip;
};

struct EvalMetrics {
    long long frames = 0;
    int clips = 0;
    double mpjpe_cm = 0, mpjpe_root_relative_cm = 0, mpjre_deg = 0, mpjve_cm_s = 0, hand_error_cm = 0;
    double upper_body_cm = 0, lower_body_cm = 0;  // MPJPE of Spine..hands / of Hips and legs
    double jitter = 0, jitter_gt = 0;                   // m/s^3
    double foot_sliding_cm_s = 0, foot_sliding_gt_cm_s = 0;
    // Still stance (metrics.h still_stance: the true feet planted, the true head slower than
    // 5 cm/s): frames, and the avatar's foot drift (horizontal) and lift (vertical) from where each
    // ankle / toe was when the interval began; worst clip (max) and the mean over clips weighted
    // by their still frames. A clip's first kStillSettleSeconds are left out: the estimator's start,
    // when a still user's first pin (placed at the average person's stance before the network has
    // settled) steps once to the network's stance for them (ik_body.h FootPlant).
    long long still_frames = 0;
    double still_drift_cm = 0, still_lift_cm = 0, still_drift_mean_cm = 0, still_lift_mean_cm = 0;
};

inline constexpr float kStillSettleSeconds = 0.5f;

struct ClipEval {
    std::string name, operator_id, label, group;
    EvalMetrics metrics;
    // With EvalOptions::keep_sequences: the body frames scored, estimate and truth (world
    // positions; times on the recording's clock).
    JointSequence estimate, truth;
    std::vector<double> times;
};

struct EvalReport {
    std::vector<ClipEval> clips;
    EvalMetrics overall;
    std::map<std::string, EvalMetrics> by_group, by_label, by_operator;
};

// Throws std::invalid_argument naming the clip when it cannot be evaluated (no frame produced,
// target not on the model's skeleton layout).
ClipEval evaluate_clip(const Model& model, const DatasetClip& clip, const EvalOptions& options = {});
EvalReport evaluate(const Model& model, const std::vector<DatasetClip>& clips, const EvalOptions& options = {});

// {"mpjpe_cm":..., "mpjre_deg":..., "jitter":..., "groups":{"creator":{...},...},
//  "labels":{...}, "operators":{...}, "per_clip":[{"name":...,...}]}
std::string report_json(const EvalReport& report);
// The published Table 1 layout (MPJPE per motion class, creators vs others) and the other metrics.
std::string report_table(const EvalReport& report);

}  // namespace intentbody
