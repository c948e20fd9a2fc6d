// Adapting a trained model to one user from a short session of their own data (the published
// method's remedy for users the model never saw): the user's recorded expression of target motions
// they watched, paired with those targets (a dataset, as `intentbody synth` or a guided session
// writes it). The LSTMs stay as trained; what changes (model.h AdaptedWeights) is
// - the input adapter (AdaptOptions): a gain and an offset per tracked axis that map how far this
//   user leans, reaches and turns onto what the network knows, folded into the pose network's
//   input normalisation and fit by gradient descent through the frozen pose network; then
// - the two readouts (each network's output Linear, fc), refit in closed form on the adapted
//   network's hidden states, a ridge regression pulled towards the base weights:
//     W = argmin |W Z - Y|^2 + lambda N |W - W0|^2
//   with Z the LSTM's hidden states (plus a constant 1 for the bias) over the session's frames,
//   Y the targets in the network's normalised output units and N the frames. The pose readout
//   comes first; the root readout is then fit on the root LSTM run over the adapted pose outputs,
//   as the estimator feeds it. lambda is chosen per readout by 4-fold cross-validation over the
//   fit clips (held-back clips predicted best).
// `check_fraction` of the session's clips are never fit: they choose between the adapter alone and
// the adapter with the readouts, and the adaptation is refused when it does not lower their score
// (the caller's: the tools pass the evaluator's MPJPE, evaluation/eval.h, the model run as the
// layer runs it).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "estimator/model.h"
#include "estimator/model_file.h"
#include "motion/dataset.h"

namespace intentbody {

// What adapt_model fits: the input adapter (the pose network's input normalisation), the two
// readouts, or the adapter first and then the readouts on top of it.
enum class AdaptFit { kInputs, kReadouts, kBoth };
// Each fit by name ("inputs" | "readouts" | "both", adapt --fit) and what it does (reports), one table.
struct AdaptFitInfo {
    AdaptFit fit;
    const char* name;
    const char* method;
};
inline constexpr AdaptFitInfo kAdaptFits[] = {
    {AdaptFit::kInputs, "inputs", "input adapter (a gain and an offset per tracked axis)"},
    {AdaptFit::kReadouts, "readouts", "readouts refit (ridge towards the base)"},
    {AdaptFit::kBoth, "both", "input adapter, then the readouts refit on it (ridge towards the base)"}};
const AdaptFitInfo& adapt_fit_info(AdaptFit f);
bool parse_adapt_fit(const std::string& s, AdaptFit* out);

struct AdaptOptions {
    AdaptFit fit = AdaptFit::kBoth;
    // The input adapter: per tracked axis (the head's three rotation axes; x, y, z of the head and
    // of each hand) a gain g and an offset c in the input's own units, x -> g x + c on the rotation
    // or position and g v, g a on its velocity and acceleration: how far this user leans, reaches
    // and turns, and where they sit, mapped onto what the network knows. It folds into the pose
    // network's input normalisation (in_mean' = (in_mean - c) / g, in_std' = in_std / g), so the
    // layer runs it at no cost. Fit by Adam on the pose network's MSE through the frozen network
    // (backpropagation through time), with a pull of `input_pull` x ((g - 1)^2 + (c / 0.1 m)^2)
    // per axis towards no change; g is kept in [0.25, 4].
    int input_iterations = 60;  // 150 fit no better (docs/results.md, "Calibration with an input adapter")
    float input_learning_rate = 0.02f;
    float input_pull = 0.01f;
    int threads = 2;
    double check_fraction = 0.25;  // of the clips (at least one clip each side)
    std::vector<double> lambdas = {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0};
    int warmup_frames = 8;  // frames after each clip's start left out of the fit (state still forming)
    // A person's own clips, for a base on the operator's clock: the reaction delays tried (seconds).
    double max_delay_s = 0.8, delay_step_s = 0.05;
};

struct AdaptResult {
    Adaptation adaptation;  // the adapted weights, for save_adaptation (about_json left "{}")
    Model model;            // the base with them applied (the base itself when refused)
    bool accepted = false;  // false: the adaptation did not lower the check clips' score
    // What the adaptation holds: AdaptOptions::fit, but kBoth gives kInputs when the readouts
    // refit on top of the adapter scores no better on the check clips than the adapter alone.
    AdaptFit fitted = AdaptFit::kBoth;
    double pose_lambda = 0, root_lambda = 0;  // 0 when the readouts were not refit
    std::vector<float> input_gain, input_offset;  // per axis (head rotation x, y, z; head, left, right x, y, z); empty when not fit
    double input_fit_mse_before = 0, input_fit_mse_after = 0;  // the pose network's MSE on the fit clips
    double base_check_mpjpe_cm = 0, adapted_check_mpjpe_cm = 0;  // the score of the check clips
    int fit_clips = 0, check_clips = 0;
    long long fit_frames = 0, check_frames = 0;
    double seconds = 0;  // wall time of the whole adaptation, the check included
    double user_delay_s = -1;  // the reaction delay found for a person's own clips; -1: none were shifted
};

// How well a model does on clips, lower is better, in cm: the tools pass
//   [](const Model& m, const std::vector<DatasetClip>& c) { return evaluate(m, c).overall.mpjpe_cm; }
using ModelScore = std::function<double(const Model&, const std::vector<DatasetClip>&)>;

// A base model trained on the operator's clock (train_model.h trained_target_clock) is adapted to
// the session on that clock too: its seated clips of simulated operators are put on their
// operator's clock first (dataset.h put_on_operator_clock); a person's own clips (a guided session:
// no simulated operator to read the clock from) get their targets delayed by the user's reaction
// delay, the shift in [0, max_delay_s] under which the base model, which follows the expression,
// scores best on them (user_delay_s).
// Throws std::invalid_argument when the session has fewer than two clips or a clip does not fit
// the model (training/train_data.h make_training_sequence).
AdaptResult adapt_model(const Model& base, const std::vector<DatasetClip>& session, const ModelScore& score,
                        const AdaptOptions& options = {});

}  // namespace intentbody
