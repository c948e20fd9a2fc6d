#include "training/train_lstm.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "training/fk_grad.h"
#include "estimator/pose_codec.h"
#include "training/train_rng.h"

// GCC 12 reports Eigen's AVX-512 packet code in the gate loops as "maybe uninitialized" (a known
// false positive on partial packets); the values are all written before use.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif

namespace intentbody {
namespace {

void fill_uniform(float* p, Eigen::Index n, float bound, TrainRng& rng) {
    for (Eigen::Index i = 0; i < n; ++i) p[i] = rng.uniform(-bound, bound);
}

template <typename Block>
void sigmoid_inplace(Block&& b) {
    b = (1.f + (-b.array()).exp()).inverse().matrix();
}

}  // namespace

NetworkWeights init_network(int input_size, int hidden_size, int layers, int output_size, uint64_t seed) {
    if (input_size <= 0 || hidden_size <= 0 || layers <= 0 || output_size <= 0)
        throw std::invalid_argument("init_network: sizes must be positive (in " + std::to_string(input_size) +
                                    ", hidden " + std::to_string(hidden_size) + ", layers " +
                                    std::to_string(layers) + ", out " + std::to_string(output_size) + ")");
    TrainRng rng(seed);
    NetworkWeights net = sized_network(input_size, hidden_size, layers, output_size);
    const float k = 1.f / std::sqrt(float(hidden_size));
    for (LstmLayerWeights& w : net.lstm) {
        fill_uniform(w.w_ih.data(), w.w_ih.size(), k, rng);
        fill_uniform(w.w_hh.data(), w.w_hh.size(), k, rng);
        fill_uniform(w.b_ih.data(), w.b_ih.size(), k, rng);
        fill_uniform(w.b_hh.data(), w.b_hh.size(), k, rng);
    }
    fill_uniform(net.fc.weight.data(), net.fc.weight.size(), k, rng);
    fill_uniform(net.fc.bias.data(), net.fc.bias.size(), k, rng);
    net.in_mean.setZero();
    net.in_std.setOnes();
    net.out_mean.setZero();
    net.out_std.setOnes();
    return net;
}

void set_normalisation(NetworkWeights& net, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets,
                       float min_std) {
    auto stats = [min_std](const Eigen::MatrixXf& m, Eigen::VectorXf& mean, Eigen::VectorXf& stdev) {
        if (m.cols() == 0) throw std::invalid_argument("set_normalisation: no data columns");
        // Accumulate in double: datasets have 1e5+ frames and float sums drift.
        const Eigen::MatrixXd d = m.cast<double>();
        const Eigen::VectorXd mu = d.rowwise().mean();
        const Eigen::VectorXd var = (d.colwise() - mu).array().square().rowwise().mean();
        mean = mu.cast<float>();
        stdev = var.array().sqrt().max(double(min_std)).cast<float>().matrix();
    };
    if (inputs.rows() != net.input_size() || targets.rows() != net.output_size())
        throw std::invalid_argument("set_normalisation: data has " + std::to_string(inputs.rows()) + " inputs and " +
                                    std::to_string(targets.rows()) + " outputs, network expects " +
                                    std::to_string(net.input_size()) + " and " + std::to_string(net.output_size()));
    stats(inputs, net.in_mean, net.in_std);
    stats(targets, net.out_mean, net.out_std);
}

void renormalise(NetworkWeights& net, const Eigen::MatrixXf& inputs, const Eigen::MatrixXf& targets, float min_std) {
    struct Stats {
        Eigen::VectorXf in_mean, in_std, out_mean, out_std;
    };
    const Stats before{net.in_mean, net.in_std, net.out_mean, net.out_std};
    set_normalisation(net, inputs, targets, min_std);
    auto at_floor = [min_std](float s) { return s <= min_std * 1.0001f; };
    // The first layer sees (x - m) / s: with x = s' x' + m', W x_old + b = W diag(s'/s) x' + b + W (m' - m) / s.
    // An input the start's data held still (its std at the floor) starts with a zero column: the
    // start never learned what it does there, and its weights scaled to the new spread (up to 481x
    // on the seated model, whose classes move 39 of 75 pose values) answer new motion with noise.
    // On the start's own data that input sat at its mean, so the function there is unchanged.
    LstmLayerWeights& first = net.lstm.front();
    const Eigen::ArrayXf seen = before.in_std.unaryExpr([&](float s) { return at_floor(s) ? 0.f : 1.f; }).array();
    const Eigen::VectorXf shift = (seen * (net.in_mean - before.in_mean).array() / before.in_std.array()).matrix();
    first.b_ih += first.w_ih * shift;
    first.w_ih = first.w_ih * (seen * net.in_std.array() / before.in_std.array()).matrix().asDiagonal();
    // An output the new data hold still keeps the start's std: at the floor, the start's own
    // motion there would count a thousand times over in the loss.
    for (Eigen::Index d = 0; d < net.out_std.size(); ++d)
        if (at_floor(net.out_std(d))) net.out_std(d) = std::max(net.out_std(d), before.out_std(d));
    // The readout gives y = s (F h + c) + m; the same y = s' (F' h + c') + m'.
    const Eigen::ArrayXf ratio = before.out_std.array() / net.out_std.array();
    net.fc.weight = ratio.matrix().asDiagonal() * net.fc.weight;
    net.fc.bias = (ratio * net.fc.bias.array() + (before.out_mean - net.out_mean).array() / net.out_std.array()).matrix();
}

StreamState zero_state(const NetworkWeights& net, int batch) {
    StreamState s;
    for (const auto& l : net.lstm) {
        s.h.push_back(Eigen::MatrixXf::Zero(l.hidden_size(), batch));
        s.c.push_back(Eigen::MatrixXf::Zero(l.hidden_size(), batch));
    }
    return s;
}

std::vector<TensorSpan> trainable_tensors(NetworkWeights& net) {
    std::vector<TensorSpan> t;
    for (auto& l : net.lstm) {
        t.push_back({l.w_ih.data(), l.w_ih.size()});
        t.push_back({l.w_hh.data(), l.w_hh.size()});
        t.push_back({l.b_ih.data(), l.b_ih.size()});
        t.push_back({l.b_hh.data(), l.b_hh.size()});
    }
    t.push_back({net.fc.weight.data(), net.fc.weight.size()});
    t.push_back({net.fc.bias.data(), net.fc.bias.size()});
    return t;
}

NetworkWeights zeros_like(const NetworkWeights& net) {
    NetworkWeights z = net;
    for (auto& s : trainable_tensors(z)) std::fill(s.data, s.data + s.size, 0.f);
    return z;
}

// One column range of the batch: its own activations, caches and gradient.
struct LstmTrainer::Worker {
    struct LayerCache {
        Eigen::MatrixXf gates;   // [4H, N]: activations i, f, g, o (forward), then dA (backward)
        Eigen::MatrixXf c, tanh_c, h, h_prev, c_prev;  // [H, N]
    };
    int b0 = 0, b1 = 0;
    std::vector<LayerCache> layers;
    Eigen::MatrixXf x, yt, y, dy, dh, dh_below, dh_next, dc_next, dht, dct;
    Eigen::ArrayXXf i_act;  // the input gate's activation, kept while its slot is overwritten
    std::vector<uint8_t> reset;
    Eigen::VectorXf w;
    NetworkWeights grad;
    double loss_sum = 0.0, fk_sum = 0.0, velocity_sum = 0.0;
    // Extra loss terms: their own scratch, sized once, so the per-frame loops never allocate.
    std::unique_ptr<PoseFk> fk;
    Eigen::VectorXf y_raw, e, gy;
    Eigen::VectorXf p_pred, p_target, g_pos;
    Eigen::MatrixXf keep, top_kept;  // dropout: the mask (0 or 1 / (1 - p)) and the kept output

    struct Scales {
        double denom;           // MSE: weight sum * output dims
        double frame_weights;   // FK: weight sum over the chunk's frames
        double pair_weights;    // velocity: weight sum over the chunk's frame pairs
    };
    struct Dropout {
        float p;
        uint64_t seed;  // already mixed with the optimisation step
    };
    void run(const NetworkWeights& net, const SequenceChunk& chunk, StreamState& state, const ExtraLosses& extra,
             const Scales& scales, const Dropout& dropout, bool need_grad);
    void fk_term(const NetworkWeights& net, const SequenceChunk& chunk, float weight, int anchor,
                 double frame_weights, bool need_grad);
    void velocity_term(float weight, double pair_weights, bool need_grad);
};

// Columns are this worker's (t * Bw + b); targets are read raw from the chunk (t * B + b0 + b), so
// the target positions come from the exact target vectors.
void LstmTrainer::Worker::fk_term(const NetworkWeights& net, const SequenceChunk& chunk, float weight, int anchor,
                                  double frame_weights, bool need_grad) {
    const int Bw = b1 - b0, N = int(y.cols()), D = int(y.rows()), J = fk->joints();
    y_raw.resize(D);
    gy.resize(D);
    p_pred.resize(3 * J);
    p_target.resize(3 * J);
    g_pos.resize(3 * J);
    const float inv_j = 1.f / float(J);
    const float g_scale = float(2.0 * weight / (double(J) * std::max(frame_weights, 1e-12)));
    for (int i = 0; i < N; ++i) {
        if (w[i] == 0.f) continue;
        const int src = (i / Bw) * chunk.batch + b0 + i % Bw;
        fk->forward(chunk.targets.col(src).data(), p_target.data());
        y_raw = y.col(i).cwiseProduct(net.out_std) + net.out_mean;
        fk->forward(y_raw.data(), p_pred.data());  // last: backward() uses this one
        g_pos = p_pred - p_target;
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        if (anchor >= 0) {  // d_k = e_k - e_anchor; dL/dp_anchor = -sum_k d_k
            const Eigen::Vector3f e_anchor = g_pos.segment<3>(3 * anchor);
            for (int k = 0; k < J; ++k) {
                g_pos.segment<3>(3 * k) -= e_anchor;
                sum += g_pos.segment<3>(3 * k);
            }
        }
        fk_sum += double(w[i]) * double(g_pos.squaredNorm() * inv_j);
        if (anchor >= 0) g_pos.segment<3>(3 * anchor) -= sum;
        if (!need_grad) continue;
        g_pos *= g_scale * w[i];
        gy.setZero();
        fk->backward(g_pos.data(), gy.data());
        dy.col(i) += gy.cwiseProduct(net.out_std);
    }
}

void LstmTrainer::Worker::velocity_term(float weight, double pair_weights, bool need_grad) {
    const int Bw = b1 - b0, N = int(y.cols()), D = int(y.rows());
    e.resize(D);
    const float g_scale = float(2.0 * weight / (std::max(pair_weights, 1e-12) * D));
    for (int i = Bw; i < N; ++i) {
        const int k = i - Bw;  // the same stream one step earlier
        const float u = std::min(w[i], w[k]);
        if (reset[i] || u == 0.f) continue;
        e = (y.col(i) - y.col(k)) - (yt.col(i) - yt.col(k));
        velocity_sum += double(u) * double(e.squaredNorm());
        if (!need_grad) continue;
        e *= g_scale * u;
        dy.col(i) += e;
        dy.col(k) -= e;
    }
}

void LstmTrainer::Worker::run(const NetworkWeights& net, const SequenceChunk& chunk, StreamState& state,
                              const ExtraLosses& extra, const Scales& scales, const Dropout& dropout,
                              bool need_grad) {
    const int T = chunk.steps, B = chunk.batch, Bw = b1 - b0, N = T * Bw;
    const int L = int(net.lstm.size());
    const double denom = scales.denom;
    loss_sum = fk_sum = velocity_sum = 0.0;
    if (Bw <= 0) return;
    // Gather this worker's columns, normalised.
    x.resize(net.input_size(), N);
    yt.resize(net.output_size(), N);
    reset.resize(N);
    w.resize(N);
    const Eigen::VectorXf in_scale = net.in_std.cwiseInverse(), out_scale = net.out_std.cwiseInverse();
    for (int t = 0; t < T; ++t)
        for (int b = b0; b < b1; ++b) {
            const int src = t * B + b, dst = t * Bw + (b - b0);
            x.col(dst) = (chunk.inputs.col(src) - net.in_mean).cwiseProduct(in_scale);
            yt.col(dst) = (chunk.targets.col(src) - net.out_mean).cwiseProduct(out_scale);
            reset[dst] = chunk.reset.empty() ? 0 : chunk.reset[src];
            w[dst] = chunk.weight.size() ? chunk.weight[src] : 1.f;
        }

    // Forward, layer by layer over the whole chunk: the input product is one large GEMM.
    layers.resize(L);
    const Eigen::MatrixXf* input = &x;
    for (int l = 0; l < L; ++l) {
        const LstmLayerWeights& W = net.lstm[l];
        const int H = W.hidden_size();
        LayerCache& C = layers[l];
        C.gates.resize(4 * H, N);
        C.c.resize(H, N);
        C.tanh_c.resize(H, N);
        C.h.resize(H, N);
        C.h_prev.resize(H, N);
        C.c_prev.resize(H, N);
        C.gates.noalias() = W.w_ih * (*input);
        C.gates.colwise() += W.b_ih + W.b_hh;
        for (int t = 0; t < T; ++t) {
            auto hp = C.h_prev.middleCols(t * Bw, Bw);
            auto cp = C.c_prev.middleCols(t * Bw, Bw);
            if (t == 0) {
                hp = state.h[l].middleCols(b0, Bw);
                cp = state.c[l].middleCols(b0, Bw);
            } else {
                hp = C.h.middleCols((t - 1) * Bw, Bw);
                cp = C.c.middleCols((t - 1) * Bw, Bw);
            }
            for (int b = 0; b < Bw; ++b)
                if (reset[t * Bw + b]) {
                    hp.col(b).setZero();
                    cp.col(b).setZero();
                }
            auto A = C.gates.middleCols(t * Bw, Bw);
            A.noalias() += W.w_hh * hp;
            sigmoid_inplace(A.topRows(2 * H));  // i, f
            A.middleRows(2 * H, H) = A.middleRows(2 * H, H).array().tanh().matrix();  // g
            sigmoid_inplace(A.bottomRows(H));   // o
            auto ct = C.c.middleCols(t * Bw, Bw);
            ct = A.middleRows(H, H).cwiseProduct(cp) + A.topRows(H).cwiseProduct(A.middleRows(2 * H, H));
            auto tc = C.tanh_c.middleCols(t * Bw, Bw);
            tc = ct.array().tanh().matrix();
            C.h.middleCols(t * Bw, Bw) = A.bottomRows(H).cwiseProduct(tc);
        }
        state.h[l].middleCols(b0, Bw) = C.h.rightCols(Bw);
        state.c[l].middleCols(b0, Bw) = C.c.rightCols(Bw);
        input = &C.h;
    }
    const bool drop = need_grad && dropout.p > 0.f;
    if (drop) {  // one draw per unit and frame, from (seed, stream column, time): any thread split
        const Eigen::MatrixXf& h = layers.back().h;
        keep.resize(h.rows(), N);
        const float scale = 1.f / (1.f - dropout.p);
        for (int t = 0; t < T; ++t)
            for (int b = 0; b < Bw; ++b) {
                TrainRng rng(dropout.seed ^ (uint64_t(t * B + b0 + b) * 0x9E3779B97F4A7C15ull));
                for (Eigen::Index k = 0; k < h.rows(); ++k)
                    keep(k, t * Bw + b) = rng.uniform() < dropout.p ? 0.f : scale;
            }
        top_kept = h.cwiseProduct(keep);
    }
    const Eigen::MatrixXf& top = drop ? top_kept : layers.back().h;
    y.noalias() = net.fc.weight * top;
    y.colwise() += net.fc.bias;
    dy = y - yt;
    loss_sum = (dy.colwise().squaredNorm().transpose().cast<double>().array() * w.cast<double>().array()).sum();
    // The extra terms add their gradients to dy once it holds the MSE's.
    if (need_grad) dy = dy * Eigen::DiagonalMatrix<float, Eigen::Dynamic>((w * float(2.0 / denom)).eval());
    if (extra.fk_weight > 0.f) fk_term(net, chunk, extra.fk_weight, extra.fk_anchor, scales.frame_weights, need_grad);
    if (extra.velocity_weight > 0.f) velocity_term(extra.velocity_weight, scales.pair_weights, need_grad);
    if (!need_grad) return;

    // Backward.
    grad.fc.weight.noalias() = dy * top.transpose();
    grad.fc.bias = dy.rowwise().sum();
    dh.noalias() = net.fc.weight.transpose() * dy;
    if (drop) dh = dh.cwiseProduct(keep);
    for (int l = L - 1; l >= 0; --l) {
        const LstmLayerWeights& W = net.lstm[l];
        const int H = W.hidden_size();
        LayerCache& C = layers[l];
        dh_next.setZero(H, Bw);  // truncation: nothing flows back from after the chunk
        dc_next.setZero(H, Bw);
        for (int t = T - 1; t >= 0; --t) {
            auto G = C.gates.middleCols(t * Bw, Bw);
            const auto tc = C.tanh_c.middleCols(t * Bw, Bw).array();
            const auto cp = C.c_prev.middleCols(t * Bw, Bw).array();
            auto gi = G.topRows(H).array();
            auto gf = G.middleRows(H, H).array();
            auto gg = G.middleRows(2 * H, H).array();
            auto go = G.bottomRows(H).array();
            dht = dh.middleCols(t * Bw, Bw) + dh_next;
            dct = (dc_next.array() + dht.array() * go * (1.f - tc.square())).matrix();
            dc_next = (dct.array() * gf).matrix();
            // Overwrite activations by pre-activation gradients; each line reads only its own gate
            // (and gates not yet overwritten).
            go = dht.array() * tc * go * (1.f - go);
            gf = dct.array() * cp * gf * (1.f - gf);
            i_act = gi;  // a member: sized once, not an allocation per time step
            gi = dct.array() * gg * i_act * (1.f - i_act);
            gg = dct.array() * i_act * (1.f - gg.square());
            dh_next.noalias() = W.w_hh.transpose() * G;
            for (int b = 0; b < Bw; ++b)
                if (reset[t * Bw + b]) {  // the state before a reset was a constant zero
                    dh_next.col(b).setZero();
                    dc_next.col(b).setZero();
                }
        }
        const Eigen::MatrixXf& in_l = l == 0 ? x : layers[l - 1].h;
        LstmLayerWeights& g = grad.lstm[l];
        g.w_ih.noalias() = C.gates * in_l.transpose();
        g.w_hh.noalias() = C.gates * C.h_prev.transpose();
        g.b_ih = C.gates.rowwise().sum();
        g.b_hh = g.b_ih;
        if (l > 0) {
            dh_below.noalias() = W.w_ih.transpose() * C.gates;
            dh.swap(dh_below);
        }
    }
}

LstmTrainer::LstmTrainer(NetworkWeights& net, const AdamOptions& options, int threads)
    : net_(net), options_(options) {
    if (net.lstm.empty()) throw std::invalid_argument("LstmTrainer: network has no LSTM layer");
    const int n = std::max(1, threads);
    for (int i = 0; i < n; ++i) {
        workers_.push_back(std::make_unique<Worker>());
        workers_.back()->grad = zeros_like(net);
    }
    grad_ = zeros_like(net);
    m_ = zeros_like(net);
    v_ = zeros_like(net);
}

LstmTrainer::~LstmTrainer() = default;

void LstmTrainer::set_extra_losses(const ExtraLosses& extra) {
    if (!(extra.fk_weight >= 0.f) || !(extra.velocity_weight >= 0.f))
        throw std::invalid_argument("LstmTrainer: fk_weight and velocity_weight must be >= 0 (found " +
                                    std::to_string(extra.fk_weight) + ", " + std::to_string(extra.velocity_weight) +
                                    ")");
    if (extra.fk_weight > 0.f) {
        const int dims = pose_dims(extra.rotation, extra.skeleton.size());
        if (extra.skeleton.size() == 0 || dims != net_.output_size())
            throw std::invalid_argument("LstmTrainer: fk_weight > 0 needs a pose network: its output has " +
                                        std::to_string(net_.output_size()) + " dimensions, a pose vector of " +
                                        std::to_string(extra.skeleton.size()) + " joints has " +
                                        std::to_string(dims));
        if (extra.fk_anchor < -1 || extra.fk_anchor >= extra.skeleton.size())
            throw std::invalid_argument("LstmTrainer: fk_anchor must be -1 or a joint of the skeleton (found " +
                                        std::to_string(extra.fk_anchor) + ")");
        for (auto& w : workers_) w->fk = std::make_unique<PoseFk>(extra.skeleton, extra.rotation);
    }
    extra_ = extra;
}

void LstmTrainer::set_dropout(float p, uint64_t seed) {
    if (!(p >= 0.f && p < 1.f))
        throw std::invalid_argument("LstmTrainer: dropout must be in [0, 1) (found " + std::to_string(p) + ")");
    dropout_ = p;
    dropout_seed_ = seed;
}

double LstmTrainer::loss_and_gradient(const SequenceChunk& chunk, StreamState& state, NetworkWeights* out_grad) {
    const int T = chunk.steps, B = chunk.batch;
    if (T <= 0 || B <= 0 || chunk.inputs.rows() != net_.input_size() || chunk.inputs.cols() != T * B ||
        chunk.targets.rows() != net_.output_size() || chunk.targets.cols() != T * B ||
        (!chunk.reset.empty() && int(chunk.reset.size()) != T * B) ||
        (chunk.weight.size() && chunk.weight.size() != T * B))
        throw std::invalid_argument("LstmTrainer: chunk shapes do not match the network (in " +
                                    std::to_string(net_.input_size()) + ", out " +
                                    std::to_string(net_.output_size()) + ", steps*batch " +
                                    std::to_string(T * B) + ")");
    if (int(state.h.size()) != int(net_.lstm.size()) || state.h[0].cols() != B)
        throw std::invalid_argument("LstmTrainer: stream state does not match the network or batch");
    const double wsum = chunk.weight.size() ? double(chunk.weight.cast<double>().sum()) : double(T) * B;
    const double denom = std::max(wsum, 1e-12) * net_.output_size();
    Worker::Scales scales{denom, wsum, 0.0};
    if (extra_.velocity_weight > 0.f)  // global, so every worker's gradient has the same scale
        for (int t = 1; t < T; ++t)
            for (int b = 0; b < B; ++b) {
                const int i = t * B + b;
                if (!chunk.reset.empty() && chunk.reset[size_t(i)]) continue;
                scales.pair_weights += chunk.weight.size() ? std::min(chunk.weight[i], chunk.weight[i - B]) : 1.f;
            }

    // Column ranges: equal shares, fixed assignment, so the sum order never changes.
    const int n = std::min<int>(int(workers_.size()), B);
    for (int i = 0; i < int(workers_.size()); ++i) {
        workers_[i]->b0 = i < n ? B * i / n : 0;
        workers_[i]->b1 = i < n ? B * (i + 1) / n : 0;
    }
    const bool need_grad = out_grad != nullptr;
    const Worker::Dropout dropout{dropout_, dropout_seed_ ^ (uint64_t(step_ + 1) * 0xD1B54A32D192ED03ull)};
    std::vector<std::thread> threads;
    for (int i = 1; i < n; ++i)
        threads.emplace_back([&, i] { workers_[i]->run(net_, chunk, state, extra_, scales, dropout, need_grad); });
    workers_[0]->run(net_, chunk, state, extra_, scales, dropout, need_grad);
    for (auto& t : threads) t.join();

    double loss = 0.0, fk = 0.0, velocity = 0.0;
    outputs_.resize(net_.output_size(), T * B);
    for (int i = 0; i < n; ++i) {
        const Worker& wk = *workers_[i];
        loss += wk.loss_sum;
        fk += wk.fk_sum;
        velocity += wk.velocity_sum;
        const int Bw = wk.b1 - wk.b0;
        for (int t = 0; t < T; ++t)
            for (int b = 0; b < Bw; ++b)
                outputs_.col(t * B + wk.b0 + b) =
                    wk.y.col(t * Bw + b).cwiseProduct(net_.out_std) + net_.out_mean;
    }
    if (need_grad) {
        auto dst = trainable_tensors(*out_grad);
        for (int i = 0; i < n; ++i) {
            auto src = trainable_tensors(workers_[i]->grad);
            for (size_t k = 0; k < dst.size(); ++k) {
                Eigen::Map<Eigen::VectorXf> d(dst[k].data, dst[k].size);
                Eigen::Map<const Eigen::VectorXf> s(src[k].data, src[k].size);
                if (i == 0) d = s;
                else d += s;
            }
        }
    }
    terms_.mse = loss / denom;
    terms_.fk_m2 = extra_.fk_weight > 0.f ? fk / std::max(wsum, 1e-12) : 0.0;
    terms_.velocity = scales.pair_weights > 0.0 ? velocity / (scales.pair_weights * net_.output_size()) : 0.0;
    if (extra_.fk_weight == 0.f && extra_.velocity_weight == 0.f) return terms_.mse;
    return terms_.mse + extra_.fk_weight * terms_.fk_m2 + extra_.velocity_weight * terms_.velocity;
}

double LstmTrainer::train_step(const SequenceChunk& chunk, StreamState& state) {
    const double loss = loss_and_gradient(chunk, state, &grad_);
    auto g = trainable_tensors(grad_), p = trainable_tensors(net_), m = trainable_tensors(m_),
         v = trainable_tensors(v_);
    double sq = 0.0;
    for (auto& s : g) sq += Eigen::Map<Eigen::VectorXf>(s.data, s.size).cast<double>().squaredNorm();
    grad_norm_ = std::sqrt(sq);
    float scale = 1.f;
    if (options_.clip_norm > 0.f && grad_norm_ > options_.clip_norm) scale = float(options_.clip_norm / grad_norm_);
    if (!std::isfinite(grad_norm_)) return loss;  // skip the update rather than poison the weights
    ++step_;
    const float b1 = options_.beta1, b2 = options_.beta2;
    const float c1 = 1.f / (1.f - std::pow(b1, float(step_))), c2 = 1.f / (1.f - std::pow(b2, float(step_)));
    const float lr = options_.learning_rate, eps = options_.epsilon;
    for (size_t k = 0; k < p.size(); ++k) {
        Eigen::Map<Eigen::ArrayXf> pk(p[k].data, p[k].size), gk(g[k].data, g[k].size), mk(m[k].data, m[k].size),
            vk(v[k].data, v[k].size);
        gk *= scale;
        mk = b1 * mk + (1.f - b1) * gk;
        vk = b2 * vk + (1.f - b2) * gk.square();
        pk -= lr * (mk * c1) / ((vk * c2).sqrt() + eps);
    }
    return loss;
}

}  // namespace intentbody
