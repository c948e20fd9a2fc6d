#include "training/adapt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "estimator/network.h"
#include "motion/operator_sim.h"
#include "training/train_data.h"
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

}  // namespace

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
    // Pose readout on the base pose LSTM's hidden states, fit to the fit clips only.
    std::vector<Eigen::MatrixXf> pz;  // every clip's pose hidden states
    std::vector<Frames> pose_fit, root_fit;
    for (size_t i = 0; i < seqs.size(); ++i) {
        pz.push_back(hidden_states(base.pose, seqs[i].features));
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
    r.fit_clips = int(pose_fit.size());
    r.check_clips = int(check_clips.size());
    for (const Frames& f : pose_fit) r.fit_frames += f.z.cols();
    for (size_t i = 0; i < seqs.size(); ++i)
        if (is_check[i]) r.check_frames += seqs[i].features.cols();
    // Refused unless the check clips, run as the layer runs them, come out better.
    r.base_check_mpjpe_cm = score(base, check_clips);
    r.adapted_check_mpjpe_cm = score(r.model, check_clips);
    r.adaptation.pose = r.model.pose.fc;
    r.adaptation.root = r.model.root.fc;
    r.adaptation.base_fingerprint = model_fingerprint(base);
    r.accepted = r.adapted_check_mpjpe_cm < r.base_check_mpjpe_cm;
    if (!r.accepted) r.model = base;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

}  // namespace intentbody
