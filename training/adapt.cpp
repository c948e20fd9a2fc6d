#include "training/adapt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "estimator/features.h"
#include "estimator/network.h"
#include "motion/operator_sim.h"
#include "training/train_data.h"
#include "training/train_lstm.h"
#include "training/train_model.h"

namespace intentbody {

namespace {

// The network's hidden state after every frame of `in` ([inputs, T], from a reset), with a
// constant 1 appended: [H + 1, T]. The network itself gives it when its readout is the identity.
Eigen::MatrixXf hidden_states(const NetworkWeights& net, const Eigen::MatrixXf& in) {
    NetworkWeights probe = net;
    const Eigen::Index H = net.hidden_size();
    probe.fc.weight = MatrixRM::Identity(H, H);
    probe.fc.bias = Eigen::VectorXf::Zero(H);
    probe.out_mean = Eigen::VectorXf::Zero(H);
    probe.out_std = Eigen::VectorXf::Ones(H);
    LstmNetwork lstm(probe);
    Eigen::MatrixXf z(H + 1, in.cols());
    Eigen::MatrixXf x = in;  // step() reads a contiguous column
    for (Eigen::Index t = 0; t < in.cols(); ++t) lstm.step(x.col(t).data(), z.col(t).data());
    z.row(H).setOnes();
    return z;
}

// [W | b] of a readout, in normalised output units.
Eigen::MatrixXd readout(const LinearWeights& fc) {
    Eigen::MatrixXd w(fc.weight.rows(), fc.weight.cols() + 1);
    w.leftCols(fc.weight.cols()) = fc.weight.cast<double>();
    w.rightCols(1) = fc.bias.cast<double>();
    return w;
}

void set_readout(const Eigen::MatrixXd& w, LinearWeights* fc) {
    fc->weight = w.leftCols(w.cols() - 1).cast<float>();
    fc->bias = w.rightCols(1).cast<float>();
}

// One readout's frames: hidden states Z [H + 1, N] and normalised targets Y [out, N].
struct Frames {
    Eigen::MatrixXd z, y;
};

// One clip's frames after its warmup.
Frames clip_frames(const Eigen::MatrixXf& z, const Eigen::MatrixXf& target, const NetworkWeights& net, int warmup) {
    const Eigen::Index n = std::max<Eigen::Index>(0, z.cols() - warmup);
    Frames f{z.rightCols(n).cast<double>(), Eigen::MatrixXd(net.output_size(), n)};
    for (Eigen::Index k = 0; k < n; ++k)
        f.y.col(k) = ((target.col(warmup + k) - net.out_mean).cwiseQuotient(net.out_std)).cast<double>();
    return f;
}

// Sums over the clips of `clips` whose index is not `skip` modulo `folds` (skip < 0: all):
// Z Z^T, Z Y^T and the frame count.
struct Moments {
    Eigen::MatrixXd zz, zy;
    double n = 0;
};
Moments moments(const std::vector<Frames>& clips, int folds, int skip) {
    Moments m{Eigen::MatrixXd::Zero(clips.front().z.rows(), clips.front().z.rows()),
              Eigen::MatrixXd::Zero(clips.front().z.rows(), clips.front().y.rows())};
    for (size_t i = 0; i < clips.size(); ++i)
        if (skip < 0 || int(i) % folds != skip) {
            m.zz.noalias() += clips[i].z * clips[i].z.transpose();
            m.zy.noalias() += clips[i].z * clips[i].y.transpose();
            m.n += double(clips[i].z.cols());
        }
    return m;
}

// argmin |W Z - Y|^2 + lambda N |W - w0|^2
Eigen::MatrixXd ridge(const Moments& m, const Eigen::MatrixXd& w0, double lambda) {
    Eigen::MatrixXd a = m.zz;
    a.diagonal().array() += lambda * m.n;
    return a.ldlt().solve(m.zy + lambda * m.n * w0.transpose()).transpose();
}

// The readout fit to every clip with the lambda of `lambdas` that predicts held-back clips best
// (k-fold cross-validation over the clips, k = min(4, clips)).
Eigen::MatrixXd fit_readout(const Eigen::MatrixXd& w0, const std::vector<Frames>& clips,
                            const std::vector<double>& lambdas, double* chosen) {
    const int folds = int(std::min<size_t>(4, clips.size()));
    std::vector<double> err(lambdas.size(), 0.0);
    for (int f = 0; f < folds; ++f) {
        const Moments m = moments(clips, folds, f);
        for (size_t l = 0; l < lambdas.size(); ++l) {
            const Eigen::MatrixXd w = ridge(m, w0, lambdas[l]);
            for (size_t i = size_t(f); i < clips.size(); i += size_t(folds))
                err[l] += w.allFinite() ? (w * clips[i].z - clips[i].y).squaredNorm() : std::numeric_limits<double>::infinity();
        }
    }
    const size_t best = size_t(std::min_element(err.begin(), err.end()) - err.begin());
    *chosen = lambdas[best];
    const Eigen::MatrixXd w = ridge(moments(clips, folds, -1), w0, lambdas[best]);
    return w.allFinite() ? w : w0;
}

// The network's output over a clip for readout w (raw output units, [out, T]).
Eigen::MatrixXf outputs(const Eigen::MatrixXd& w, const Eigen::MatrixXf& z, const NetworkWeights& net) {
    Eigen::MatrixXf y = (w * z.cast<double>()).cast<float>();
    return (y.array().colwise() * net.out_std.array()).colwise() + net.out_mean.array();
}

// Delays the targets of `clips` by the reaction delay under which `base` scores best on them and
// returns that delay.
double shift_by_user_delay(const Model& base, const std::vector<DatasetClip*>& clips, const ModelScore& score,
                           const AdaptOptions& opt) {
    OperatorStyle clock;  // only its delay and tempo are read (on_operator_clock)
    clock.tempo = 1.f;
    std::vector<DatasetClip> trial;  // the clips with their targets shifted by the delay tried
    for (const DatasetClip* c : clips) trial.push_back(*c);
    auto shift = [&](double delay) {
        clock.reaction_delay_s = float(delay);
        for (size_t i = 0; i < clips.size(); ++i) trial[i].target = on_operator_clock(clips[i]->target, clock);
    };
    double best_delay = 0, best = std::numeric_limits<double>::infinity();
    const int steps = int(std::floor(opt.max_delay_s / std::max(opt.delay_step_s, 1e-3) + 1e-9));
    for (int k = 0; k <= steps; ++k) {
        const double d = k * opt.delay_step_s;
        shift(d);
        if (const double s = score(base, trial); s < best) best = s, best_delay = d;
    }
    shift(best_delay);
    for (size_t i = 0; i < clips.size(); ++i) clips[i]->target = std::move(trial[i].target);
    return best_delay;
}

// The input adapter's axes: the head's three rotation axes, then x, y, z of head, left hand and
// right hand (features.h's layout: rotation [0, 3), positions [3, 12), velocities [12, 21),
// accelerations [21, 30); dimensions past 30 are left alone).
constexpr int kRotationAxes = 3, kPositionAxes = 9, kAdapterAxes = kRotationAxes + kPositionAxes;
int adapter_axis(int dim) {  // -1: not adapted
    if (dim < kRotationAxes) return dim;
    if (dim < kPaperFeatureDims) return kRotationAxes + (dim - kRotationAxes) % kPositionAxes;
    return -1;
}
bool has_offset(int dim) { return dim < kAdapterAxes; }  // rotations and positions; derivatives only scale

// The pose network's input normalisation for gains g and offsets c: (g x + c - m) / s.
void fold_adapter(const NetworkWeights& base, const Eigen::VectorXd& g, const Eigen::VectorXd& c, NetworkWeights* out) {
    for (Eigen::Index i = 0; i < base.in_mean.size(); ++i) {
        const int k = adapter_axis(int(i));
        if (k < 0) continue;
        const double off = has_offset(int(i)) ? c[k] : 0.0;
        out->in_mean[i] = float((double(base.in_mean[i]) - off) / g[k]);
        out->in_std[i] = float(double(base.in_std[i]) / g[k]);
    }
}

// Fits the adapter (AdaptOptions) to the fit sequences: Adam on gains and offsets, the gradient
// taken through the frozen pose network. In normalised units the adapter is x_n -> A x_n + B with
// A = g and B = (c + (g - 1) m) / s, which is the first layer's input weights W diag(A) and bias
// b + W B: the trainer's gradients of those give the adapter's by the chain rule.
void fit_input_adapter(const NetworkWeights& base, const std::vector<const TrainingSequence*>& fit, const AdaptOptions& opt,
                       AdaptResult* r, NetworkWeights* adapted) {
    const int B = int(fit.size());
    int T = 0;
    for (const TrainingSequence* q : fit) T = std::max(T, int(q->features.cols()));
    SequenceChunk chunk;
    chunk.steps = T;
    chunk.batch = B;
    chunk.inputs = Eigen::MatrixXf::Zero(base.input_size(), Eigen::Index(T) * B);
    chunk.targets = Eigen::MatrixXf::Zero(base.output_size(), Eigen::Index(T) * B);
    chunk.reset.assign(size_t(T) * size_t(B), 0);
    chunk.weight = Eigen::VectorXf::Zero(Eigen::Index(T) * B);
    for (int b = 0; b < B; ++b) {
        const TrainingSequence& q = *fit[size_t(b)];
        for (Eigen::Index t = 0; t < Eigen::Index(T); ++t) {
            const Eigen::Index col = t * B + b, src = std::min<Eigen::Index>(t, q.features.cols() - 1);
            chunk.inputs.col(col) = q.features.col(src);  // past its end a clip holds its last frame, unweighted
            chunk.targets.col(col) = q.pose.col(src);
            chunk.weight[col] = t >= opt.warmup_frames && t < q.features.cols() ? 1.f : 0.f;
        }
        chunk.reset[size_t(b)] = 1;
    }
    NetworkWeights probe = base;
    LstmTrainer trainer(probe, AdamOptions{}, opt.threads);
    const MatrixRM& W = base.lstm.front().w_ih;
    const Eigen::VectorXf b_ih = base.lstm.front().b_ih;
    const Eigen::Index D = W.cols();
    Eigen::VectorXd g = Eigen::VectorXd::Ones(kAdapterAxes), c = Eigen::VectorXd::Zero(kAdapterAxes);
    constexpr double kOffsetScale = 0.1;  // m (or rad): an offset of this size is pulled as hard as a gain of 2
    Eigen::VectorXd m1 = Eigen::VectorXd::Zero(2 * kAdapterAxes), m2 = m1;
    NetworkWeights grad = zeros_like(base);
    Eigen::VectorXf A(D), Bn(D);
    const auto set_probe = [&] {
        for (Eigen::Index i = 0; i < D; ++i) {
            const int k = adapter_axis(int(i));
            const double m = base.in_mean[i], sd = base.in_std[i];
            A[i] = k < 0 ? 1.f : float(g[k]);
            Bn[i] = k < 0 ? 0.f : float(((has_offset(int(i)) ? c[k] : 0.0) + (g[k] - 1.0) * m) / sd);
        }
        probe.lstm.front().w_ih = W * A.asDiagonal();
        probe.lstm.front().b_ih = b_ih + W * Bn;
    };
    const double beta1 = 0.9, beta2 = 0.999;
    for (int it = 0; it <= opt.input_iterations; ++it) {
        set_probe();
        StreamState state = zero_state(probe, B);
        const bool last = it == opt.input_iterations;
        const double mse = trainer.loss_and_gradient(chunk, state, last ? nullptr : &grad);
        if (it == 0) r->input_fit_mse_before = mse;
        if (last) {
            r->input_fit_mse_after = mse;
            break;
        }
        const MatrixRM& gw = grad.lstm.front().w_ih;
        const Eigen::VectorXf dA = (gw.cwiseProduct(W)).colwise().sum().transpose();
        const Eigen::VectorXf dB = W.transpose() * grad.lstm.front().b_ih;
        Eigen::VectorXd d = Eigen::VectorXd::Zero(2 * kAdapterAxes);
        for (Eigen::Index i = 0; i < D; ++i) {
            const int k = adapter_axis(int(i));
            if (k < 0) continue;
            const double sd = base.in_std[i];
            d[k] += double(dA[i]) + double(dB[i]) * base.in_mean[i] / sd;
            if (has_offset(int(i))) d[kAdapterAxes + k] += double(dB[i]) / sd;
        }
        for (int k = 0; k < kAdapterAxes; ++k) {
            d[k] += 2.0 * opt.input_pull * (g[k] - 1.0);
            d[kAdapterAxes + k] += 2.0 * opt.input_pull * c[k] / (kOffsetScale * kOffsetScale);
        }
        for (int j = 0; j < 2 * kAdapterAxes; ++j) {
            m1[j] = beta1 * m1[j] + (1 - beta1) * d[j];
            m2[j] = beta2 * m2[j] + (1 - beta2) * d[j] * d[j];
            const double step = opt.input_learning_rate * (m1[j] / (1 - std::pow(beta1, it + 1))) /
                                (std::sqrt(m2[j] / (1 - std::pow(beta2, it + 1))) + 1e-8);
            // Offsets move in units of kOffsetScale per unit of the gain's step.
            if (j < kAdapterAxes)
                g[j] = std::clamp(g[j] - step, 0.25, 4.0);
            else
                c[j - kAdapterAxes] -= step * kOffsetScale;
        }
    }
    fold_adapter(base, g, c, adapted);
    r->input_gain.assign(g.data(), g.data() + g.size());
    r->input_offset.assign(c.data(), c.data() + c.size());
}

}  // namespace

const AdaptFitInfo& adapt_fit_info(AdaptFit f) {
    for (const AdaptFitInfo& i : kAdaptFits)
        if (i.fit == f) return i;
    return kAdaptFits[2];  // every AdaptFit is in the table
}

bool parse_adapt_fit(const std::string& s, AdaptFit* out) {
    for (const AdaptFitInfo& i : kAdaptFits)
        if (s == i.name) return *out = i.fit, true;
    return false;
}

AdaptResult adapt_model(const Model& base, const std::vector<DatasetClip>& given, const ModelScore& score,
                        const AdaptOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    if (given.size() < 2)
        throw std::invalid_argument("adaptation: session: expected at least 2 clips (one to fit, one to check), found " +
                                    std::to_string(given.size()));
    AdaptResult r;
    std::vector<DatasetClip> retimed;
    if (trained_target_clock(base) == "operator") {
        retimed = given;
        std::vector<DatasetClip*> own;  // a person's clips: their clock is found below
        for (DatasetClip& c : retimed)
            if (!put_on_operator_clock(&c)) own.push_back(&c);
        if (!own.empty()) r.user_delay_s = shift_by_user_delay(base, own, score, opt);
    }
    const std::vector<DatasetClip>& session = retimed.empty() ? given : retimed;
    // Every k-th clip is checked (spread over the session's motions), at least one, never all.
    const int every = std::max(2, int(std::lround(1.0 / std::clamp(opt.check_fraction, 0.01, 0.5))));
    std::vector<TrainingSequence> seqs;
    std::vector<bool> is_check;
    std::vector<DatasetClip> check_clips;
    for (size_t i = 0; i < session.size(); ++i) {
        seqs.push_back(make_training_sequence(base.meta, base.skeleton.height(), session[i]));
        is_check.push_back(int(i) % every == every - 1 || (i + 1 == session.size() && check_clips.empty()));
        if (is_check.back()) check_clips.push_back(session[i]);
    }
    r.model = base;
    std::vector<const TrainingSequence*> fit;
    for (size_t i = 0; i < seqs.size(); ++i)
        if (!is_check[i]) fit.push_back(&seqs[i]);
    if (opt.fit != AdaptFit::kReadouts) fit_input_adapter(base.pose, fit, opt, &r, &r.model.pose);
    Model inputs_only;  // kBoth: the adapter alone, the other candidate
    if (opt.fit == AdaptFit::kBoth) inputs_only = r.model;
    if (opt.fit != AdaptFit::kInputs) {
        // Pose readout on the (adapted) pose LSTM's hidden states, fit to the fit clips only.
        std::vector<Eigen::MatrixXf> pz;  // every clip's pose hidden states
        std::vector<Frames> pose_fit, root_fit;
        for (size_t i = 0; i < seqs.size(); ++i) {
            pz.push_back(hidden_states(r.model.pose, seqs[i].features));
            if (!is_check[i]) pose_fit.push_back(clip_frames(pz.back(), seqs[i].pose, base.pose, opt.warmup_frames));
        }
        const Eigen::MatrixXd pose_w = fit_readout(readout(base.pose.fc), pose_fit, opt.lambdas, &r.pose_lambda);
        set_readout(pose_w, &r.model.pose.fc);
        // Root readout on the root LSTM's hidden states over the adapted pose outputs, as the estimator feeds it.
        for (size_t i = 0; i < seqs.size(); ++i)
            if (!is_check[i])
                root_fit.push_back(clip_frames(hidden_states(base.root, outputs(pose_w, pz[i], base.pose)), seqs[i].root,
                                               base.root, opt.warmup_frames));
        set_readout(fit_readout(readout(base.root.fc), root_fit, opt.lambdas, &r.root_lambda), &r.model.root.fc);
    }
    r.fit_clips = int(fit.size());
    r.check_clips = int(check_clips.size());
    for (const TrainingSequence* q : fit) r.fit_frames += std::max<Eigen::Index>(0, q->features.cols() - opt.warmup_frames);
    for (size_t i = 0; i < seqs.size(); ++i)
        if (is_check[i]) r.check_frames += seqs[i].features.cols();
    // Refused unless the check clips, run as the layer runs them, come out better.
    r.base_check_mpjpe_cm = score(base, check_clips);
    r.adapted_check_mpjpe_cm = score(r.model, check_clips);
    r.fitted = opt.fit;
    if (opt.fit == AdaptFit::kBoth) {
        // The readouts refit on top of the adapter is kept only when the check clips say it helps.
        if (const double s = score(inputs_only, check_clips); s <= r.adapted_check_mpjpe_cm) {
            r.model = std::move(inputs_only);
            r.adapted_check_mpjpe_cm = s;
            r.fitted = AdaptFit::kInputs;
            r.pose_lambda = r.root_lambda = 0;
        }
    }
    r.adaptation.weights = adapted_weights(r.model);
    r.adaptation.base_fingerprint = model_fingerprint(base);
    r.accepted = r.adapted_check_mpjpe_cm < r.base_check_mpjpe_cm;
    if (!r.accepted) r.model = base;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

}  // namespace intentbody
