#include "training/adapt.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "estimator/network.h"
#include "training/train_data.h"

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

Frames collect(const std::vector<Eigen::MatrixXf>& z, const std::vector<const Eigen::MatrixXf*>& targets,
               const NetworkWeights& net, int warmup) {
    Eigen::Index n = 0;
    for (const auto& m : z) n += std::max<Eigen::Index>(0, m.cols() - warmup);
    Frames f{Eigen::MatrixXd(z.front().rows(), n), Eigen::MatrixXd(net.output_size(), n)};
    Eigen::Index k = 0;
    for (size_t i = 0; i < z.size(); ++i)
        for (Eigen::Index t = warmup; t < z[i].cols(); ++t, ++k) {
            f.z.col(k) = z[i].col(t).cast<double>();
            f.y.col(k) = ((targets[i]->col(t) - net.out_mean).cwiseQuotient(net.out_std)).cast<double>();
        }
    return f;
}

double mse(const Eigen::MatrixXd& w, const Frames& f) {
    return f.z.cols() ? (w * f.z - f.y).squaredNorm() / double(f.y.size()) : 0.0;
}

// The ridge solution pulled towards w0, for the lambda of `lambdas` with the least check MSE.
Eigen::MatrixXd fit_readout(const Eigen::MatrixXd& w0, const Frames& fit, const Frames& check,
                            const std::vector<double>& lambdas, double* chosen) {
    const double n = double(fit.z.cols());
    const Eigen::MatrixXd zz = fit.z * fit.z.transpose(), zy = fit.z * fit.y.transpose();
    Eigen::MatrixXd best = w0;
    double best_mse = std::numeric_limits<double>::infinity();
    *chosen = 0;
    for (double lambda : lambdas) {
        Eigen::MatrixXd a = zz;
        a.diagonal().array() += lambda * n;
        const Eigen::MatrixXd w = a.ldlt().solve(zy + lambda * n * w0.transpose()).transpose();
        const double e = mse(w, check);
        if (w.allFinite() && e < best_mse) best = w, best_mse = e, *chosen = lambda;
    }
    return best;
}

// The network's output over a clip for readout w (raw output units, [out, T]).
Eigen::MatrixXf outputs(const Eigen::MatrixXd& w, const Eigen::MatrixXf& z, const NetworkWeights& net) {
    Eigen::MatrixXf y = (w * z.cast<double>()).cast<float>();
    return (y.array().colwise() * net.out_std.array()).colwise() + net.out_mean.array();
}

}  // namespace

AdaptResult adapt_model(const Model& base, const std::vector<DatasetClip>& session, const ModelScore& score,
                        const AdaptOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    if (session.size() < 2)
        throw std::invalid_argument("adaptation: session: expected at least 2 clips (one to fit, one to check), found " +
                                    std::to_string(session.size()));
    // Every k-th clip is checked (spread over the session's motions), at least one, never all.
    const int every = std::max(2, int(std::lround(1.0 / std::clamp(opt.check_fraction, 0.01, 0.5))));
    std::vector<TrainingSequence> seqs;
    std::vector<bool> is_check;
    std::vector<DatasetClip> check_clips;
    for (size_t i = 0; i < session.size(); ++i) {
        seqs.push_back(make_training_sequence(base.meta, session[i]));
        is_check.push_back(int(i) % every == every - 1 || (i + 1 == session.size() && check_clips.empty()));
        if (is_check.back()) check_clips.push_back(session[i]);
    }
    AdaptResult r;
    r.model = base;
    // Pose readout on the base pose LSTM's hidden states.
    std::vector<Eigen::MatrixXf> pz[2];
    std::vector<const Eigen::MatrixXf*> pose_targets[2], root_targets[2];
    for (size_t i = 0; i < seqs.size(); ++i) {
        const int side = is_check[i] ? 1 : 0;
        pz[side].push_back(hidden_states(base.pose, seqs[i].features));
        pose_targets[side].push_back(&seqs[i].pose);
        root_targets[side].push_back(&seqs[i].root);
    }
    const Frames pose_fit = collect(pz[0], pose_targets[0], base.pose, opt.warmup_frames);
    const Frames pose_check = collect(pz[1], pose_targets[1], base.pose, opt.warmup_frames);
    const Eigen::MatrixXd pose_w = fit_readout(readout(base.pose.fc), pose_fit, pose_check, opt.lambdas, &r.pose_lambda);
    set_readout(pose_w, &r.model.pose.fc);
    // Root readout on the root LSTM's hidden states over the adapted pose outputs.
    std::vector<Eigen::MatrixXf> rz[2];
    for (int side = 0; side < 2; ++side)
        for (const Eigen::MatrixXf& z : pz[side]) rz[side].push_back(hidden_states(base.root, outputs(pose_w, z, base.pose)));
    const Frames root_fit = collect(rz[0], root_targets[0], base.root, opt.warmup_frames);
    const Frames root_check = collect(rz[1], root_targets[1], base.root, opt.warmup_frames);
    set_readout(fit_readout(readout(base.root.fc), root_fit, root_check, opt.lambdas, &r.root_lambda), &r.model.root.fc);
    // Refused unless the check clips, run as the layer runs them, come out better.
    r.fit_clips = int(pz[0].size());
    r.check_clips = int(pz[1].size());
    r.fit_frames = pose_fit.z.cols();
    r.check_frames = pose_check.z.cols();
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
