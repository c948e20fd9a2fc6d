#include "training/train_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <numbers>

#include "estimator/pose_codec.h"
#include "estimator/features.h"
#include "estimator/model_file.h"
#include "motion/operator_sim.h"
#include "training/train_data.h"
#include "training/train_lstm.h"
#include "training/train_rng.h"

namespace intentbody {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& name, const std::string& field, const std::string& expected,
                      const std::string& found) {
    throw std::invalid_argument(name + ": " + field + ": expected " + expected + ", found " + found);
}

// ---- checkpoints: the optimiser state of both networks, written atomically ----
constexpr char kCheckpointMagic[8] = {'I', 'B', 'C', 'K', 'P', 'T', '1', '\n'};

struct NetState {
    NetworkWeights current, best, m, v;
    int iteration = 0;
    long long adam_steps = 0;
    double best_val = 1e300;
};

void write_tensors(std::ofstream& f, NetworkWeights& w) {
    for (auto& t : trainable_tensors(w)) f.write(reinterpret_cast<const char*>(t.data), std::streamsize(t.size * 4));
}
bool read_tensors(std::ifstream& f, NetworkWeights& w) {
    for (auto& t : trainable_tensors(w)) f.read(reinterpret_cast<char*>(t.data), std::streamsize(t.size * 4));
    return bool(f);
}

void save_checkpoint(const std::string& path, const std::string& config_json, int phase, NetState& pose,
                     NetState& root) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw std::runtime_error(tmp + ": cannot write checkpoint");
        f.write(kCheckpointMagic, 8);
        const uint32_t n = uint32_t(config_json.size());
        f.write(reinterpret_cast<const char*>(&n), 4);
        f.write(config_json.data(), n);
        f.write(reinterpret_cast<const char*>(&phase), 4);
        for (NetState* s : {&pose, &root}) {
            f.write(reinterpret_cast<const char*>(&s->iteration), 4);
            f.write(reinterpret_cast<const char*>(&s->adam_steps), 8);
            f.write(reinterpret_cast<const char*>(&s->best_val), 8);
            for (NetworkWeights* w : {&s->current, &s->best, &s->m, &s->v}) write_tensors(f, *w);
        }
        if (!f) throw std::runtime_error(tmp + ": write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot replace checkpoint");
}

// False when there is no checkpoint; throws when it exists but belongs to another configuration.
bool load_checkpoint(const std::string& path, const std::string& config_json, int& phase, NetState& pose,
                     NetState& root) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    char magic[8];
    uint32_t n = 0;
    f.read(magic, 8);
    f.read(reinterpret_cast<char*>(&n), 4);
    if (!f || !std::equal(magic, magic + 8, kCheckpointMagic) || n > (1u << 24))
        throw std::runtime_error(path + ": not an intentbody training checkpoint");
    std::string cfg(n, '\0');
    f.read(cfg.data(), n);
    if (cfg != config_json)
        throw std::runtime_error(path + ": checkpoint was made with another configuration or data "
                                        "(delete it to start over); its config: " + cfg);
    f.read(reinterpret_cast<char*>(&phase), 4);
    for (NetState* s : {&pose, &root}) {
        f.read(reinterpret_cast<char*>(&s->iteration), 4);
        f.read(reinterpret_cast<char*>(&s->adam_steps), 8);
        f.read(reinterpret_cast<char*>(&s->best_val), 8);
        for (NetworkWeights* w : {&s->current, &s->best, &s->m, &s->v}) {
            if (!read_tensors(f, *w)) throw std::runtime_error(path + ": checkpoint is truncated");
            // A run that diverged (or a damaged file) must not be resumed into a model of NaNs.
            for (const TensorSpan& t : trainable_tensors(*w))
                for (Eigen::Index i = 0; i < t.size; ++i)
                    if (!std::isfinite(t.data[i]))
                        throw std::runtime_error(path + ": checkpoint holds non-finite values (delete it to start over)");
        }
    }
    return true;
}

void copy_tensors(NetworkWeights& dst, NetworkWeights& src) {
    auto d = trainable_tensors(dst), s = trainable_tensors(src);
    for (size_t k = 0; k < d.size(); ++k) std::copy(s[k].data, s[k].data + s[k].size, d[k].data);
}

Eigen::MatrixXf concat_columns(const std::vector<const Eigen::MatrixXf*>& ms) {
    Eigen::Index cols = 0;
    for (auto* m : ms) cols += m->cols();
    Eigen::MatrixXf out(ms.front()->rows(), cols);
    Eigen::Index at = 0;
    for (auto* m : ms) {
        out.middleCols(at, m->cols()) = *m;
        at += m->cols();
    }
    return out;
}

// Mean validation loss of whole sequences streamed from a zero state, as the estimator runs them:
// all sequences side by side (padding weighted 0), in chunks with the state carried.
double validation_loss(LstmTrainer& trainer, const NetworkWeights& net, const std::vector<const Eigen::MatrixXf*>& in,
                       const std::vector<const Eigen::MatrixXf*>& out, int steps) {
    if (in.empty()) return -1.0;
    const int B = int(in.size());
    Eigen::Index longest = 0;
    for (auto* m : in) longest = std::max(longest, m->cols());
    StreamState state = zero_state(net, B);
    double weighted = 0.0, frames = 0.0;
    SequenceChunk c;
    c.batch = B;
    c.steps = steps;
    for (Eigen::Index t0 = 0; t0 < longest; t0 += steps) {
        c.inputs.setZero(net.input_size(), steps * B);
        c.targets.setZero(net.output_size(), steps * B);
        c.weight.setZero(steps * B);
        c.reset.assign(size_t(steps * B), 0);
        double w = 0.0;
        for (int t = 0; t < steps; ++t)
            for (int b = 0; b < B; ++b) {
                const Eigen::Index f = t0 + t;
                if (f >= in[size_t(b)]->cols()) {
                    c.inputs.col(t * B + b) = net.in_mean;  // padding: weight 0, any finite value
                    c.targets.col(t * B + b) = net.out_mean;
                    continue;
                }
                c.inputs.col(t * B + b) = in[size_t(b)]->col(f);
                c.targets.col(t * B + b) = out[size_t(b)]->col(f);
                c.weight[t * B + b] = 1.f;
                w += 1.0;
            }
        if (w == 0.0) break;
        weighted += trainer.loss_and_gradient(c, state, nullptr) * w;
        frames += w;
    }
    return weighted / std::max(frames, 1.0);
}

void train_network(const char* name, NetworkWeights& net, NetState& st, int iterations, const TrainConfig& cfg,
                   const std::vector<const Eigen::MatrixXf*>& tr_in, const std::vector<const Eigen::MatrixXf*>& tr_out,
                   const std::vector<const Eigen::MatrixXf*>& va_in, const std::vector<const Eigen::MatrixXf*>& va_out,
                   const Eigen::VectorXf& input_noise, const ExtraLosses& extra, float dropout, uint64_t seed,
                   const std::function<void(int)>& checkpoint,
                   const std::function<void(const TrainProgress&)>& progress) {
    AdamOptions opt;
    opt.learning_rate = cfg.learning_rate;
    opt.clip_norm = cfg.clip_norm;
    LstmTrainer trainer(net, opt, cfg.threads);
    trainer.set_extra_losses(extra);
    trainer.set_dropout(dropout, seed * 0x2545F4914F6CDD1Dull);
    trainer.adam_m() = st.m;
    trainer.adam_v() = st.v;
    trainer.set_adam_steps(st.adam_steps);
    // A resumed run draws its data from a seed that depends on where it resumed, so it is
    // reproducible (though not identical to an uninterrupted run).
    ChunkSampler sampler(tr_in, tr_out, cfg.batch, cfg.steps, seed + 0x9E37ull * uint64_t(st.iteration + 1));
    sampler.set_warmup(cfg.warmup_frames, 0.25f);
    if (input_noise.size()) sampler.set_input_noise(input_noise);
    StreamState state = zero_state(net, cfg.batch);
    SequenceChunk chunk;
    const auto start = std::chrono::steady_clock::now();
    const int first = st.iteration;
    double running = 0.0;
    int running_n = 0;
    while (st.iteration < iterations) {
        const double x = double(st.iteration) / std::max(1, iterations);
        trainer.set_learning_rate(float(cfg.final_learning_rate +
                                        0.5 * (cfg.learning_rate - cfg.final_learning_rate) * (1.0 + std::cos(std::numbers::pi * x))));
        sampler.next(chunk);
        running += trainer.train_step(chunk, state);
        ++running_n;
        ++st.iteration;
        const bool validate = st.iteration % cfg.validate_every == 0 || st.iteration == iterations;
        if (validate || st.iteration % 50 == 0) {
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double fps = double(st.iteration - first) * cfg.batch * cfg.steps / std::max(secs, 1e-9);
            double val = -1.0;
            if (validate) {
                val = validation_loss(trainer, net, va_in, va_out, cfg.steps);
                const double score = val >= 0 ? val : running / running_n;
                if (score < st.best_val) {
                    st.best_val = score;
                    copy_tensors(st.best, net);
                }
                st.m = trainer.adam_m();
                st.v = trainer.adam_v();
                st.adam_steps = trainer.adam_steps();
                copy_tensors(st.current, net);
                checkpoint(st.iteration);
            }
            if (progress) {
                const double per_it = secs / std::max(1, st.iteration - first);
                progress(TrainProgress{name, st.iteration, iterations, running / std::max(1, running_n), val, fps,
                                       per_it * (iterations - st.iteration)});
            }
            running = 0.0;
            running_n = 0;
        }
    }
    copy_tensors(net, st.best);
}

RotationRep parse_rotation(const std::string& s, const std::string& name) {
    RotationRep r;
    if (!intentbody::parse_rotation(s, &r)) bad(name, "rotation", kRotationChoices, "\"" + s + "\"");
    return r;
}
FeatureFrame parse_frame(const std::string& s, const std::string& name) {
    FeatureFrame f;
    if (!parse_feature_frame(s, &f)) bad(name, "feature_frame", kFeatureFrameChoices, "\"" + s + "\"");
    return f;
}

}  // namespace

TrainConfig TrainConfig::from_json(const std::string& text, const std::string& name) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        // parse_error, and out_of_range for a number beyond double's range ("1e400"): both a bad file.
        throw std::invalid_argument(name + ": not valid JSON: " + e.what());
    }
    if (!j.is_object()) bad(name, "(top level)", "a JSON object", j.type_name());
    TrainConfig c;
    // hi keeps sizes to what can be allocated and trained (a lying config must not ask for 10^16 floats).
    auto get_int = [&](const char* key, int& v, int lo, int hi) {
        if (!j.contains(key)) return;
        const json& x = j[key];
        if (!x.is_number_integer() || (!x.is_number_unsigned() && x.get<long long>() < lo) ||
            (x.is_number_unsigned() && x.get<unsigned long long>() < static_cast<unsigned long long>(std::max(lo, 0))))
            bad(name, key, "an integer >= " + std::to_string(lo), x.dump());
        if (x.is_number_unsigned() && x.get<unsigned long long>() > static_cast<unsigned long long>(hi))
            bad(name, key, "an integer <= " + std::to_string(hi), x.dump());
        v = j[key].get<int>();
    };
    auto get_num = [&](const char* key, auto& v, double lo, double hi) {
        if (!j.contains(key)) return;
        if (!j[key].is_number() || j[key].get<double>() < lo || j[key].get<double>() > hi)
            bad(name, key, "a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", j[key].dump());
        v = decltype(v + 0)(j[key].get<double>());
    };
    auto get_str = [&](const char* key) -> std::string {
        if (!j[key].is_string()) bad(name, key, "a string", j[key].dump());
        return j[key].get<std::string>();
    };
    static const char* known[] = {"hidden", "layers", "rotation", "feature_frame", "feature_set", "frame_rate_hz",
                                  "mode", "root_output", "input_scale", "groups", "target_clock", "validation_fraction", "batch", "steps", "pose_iterations",
                                  "root_iterations", "learning_rate", "final_learning_rate", "clip_norm",
                                  "warmup_frames", "root_input_noise", "input_noise", "dropout", "fk_weight", "fk_anchor", "velocity_weight",
                                  "validate_every", "threads", "seed"};
    for (auto it = j.begin(); it != j.end(); ++it)
        if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return it.key() == k; }) ==
            std::end(known))
            bad(name, it.key(), "a known field (hidden, layers, rotation, ...; docs/training.md)", "an unknown field");
    get_int("hidden", c.hidden, 1, 4096);
    get_int("layers", c.layers, 1, 16);
    if (j.contains("rotation")) c.rotation = parse_rotation(get_str("rotation"), name);
    if (j.contains("feature_frame")) c.feature_frame = parse_frame(get_str("feature_frame"), name);
    if (j.contains("feature_set")) {
        c.feature_set = get_str("feature_set");
        if (feature_dims(c.feature_set) < 0)
            bad(name, "feature_set", feature_set_choices(), "\"" + c.feature_set + "\"");
    }
    get_num("frame_rate_hz", c.frame_rate_hz, 1.0, 1000.0);
    if (j.contains("mode")) c.mode = get_str("mode");
    if (j.contains("root_output")) {
        const std::string r = get_str("root_output");
        if (!parse_root_output(r, &c.root_output)) bad(name, "root_output", kRootOutputChoices, "\"" + r + "\"");
    }
    if (j.contains("input_scale")) {
        const std::string v = get_str("input_scale");
        if (!parse_input_scale(v, &c.input_scale)) bad(name, "input_scale", kInputScaleChoices, "\"" + v + "\"");
    }
    if (j.contains("groups")) {
        if (!j["groups"].is_array()) bad(name, "groups", "an array of group names", j["groups"].dump());
        c.groups.clear();
        for (auto& g : j["groups"]) {
            if (!g.is_string()) bad(name, "groups[]", "a string", g.dump());
            c.groups.push_back(g.get<std::string>());
        }
    }
    if (j.contains("target_clock")) {
        c.target_clock = get_str("target_clock");
        if (c.target_clock != "target" && c.target_clock != "operator")
            bad(name, "target_clock", "\"target\" or \"operator\"", "\"" + c.target_clock + "\"");
    }
    get_num("validation_fraction", c.validation_fraction, 0.0, 0.9);
    get_int("batch", c.batch, 1, 4096);
    get_int("steps", c.steps, 1, 4096);
    get_int("pose_iterations", c.pose_iterations, 0, 100000000);
    get_int("root_iterations", c.root_iterations, 0, 100000000);
    get_num("learning_rate", c.learning_rate, 1e-7, 1.0);
    get_num("final_learning_rate", c.final_learning_rate, 0.0, 1.0);
    get_num("clip_norm", c.clip_norm, 0.0, 1e6);
    get_int("warmup_frames", c.warmup_frames, 0, 1000000);
    get_num("root_input_noise", c.root_input_noise, 0.0, 10.0);
    get_num("input_noise", c.input_noise, 0.0, 10.0);
    get_num("dropout", c.dropout, 0.0, 0.9);
    get_num("fk_weight", c.fk_weight, 0.0, 1e6);
    get_num("velocity_weight", c.velocity_weight, 0.0, 1e6);
    if (j.contains("fk_anchor")) {
        c.fk_anchor = get_str("fk_anchor");
        if (c.fk_anchor != "Hips" && c.fk_anchor != "Head")
            bad(name, "fk_anchor", "\"Hips\" or \"Head\"", "\"" + c.fk_anchor + "\"");
    }
    get_int("validate_every", c.validate_every, 1, 100000000);
    get_int("threads", c.threads, 1, 256);
    const long long activations = 4LL * c.hidden * c.layers * c.batch * c.steps;  // gate values kept for BPTT
    if (activations > (1LL << 30))
        bad(name, "batch, steps, hidden, layers",
            "4 x hidden x layers x batch x steps at most 2^30 (the gate values a training step keeps)",
            std::to_string(activations));
    if (j.contains("seed")) {
        if (!j["seed"].is_number_unsigned()) bad(name, "seed", "a non-negative integer", j["seed"].dump());
        c.seed = j["seed"].get<uint64_t>();
    }
    return c;
}

std::string TrainConfig::to_json() const {
    // Floats printed with their own precision (2e-3, not 0.0020000000949949026).
    auto f = [](float v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.7g", double(v));
        return std::stod(b);
    };
    json j = {{"hidden", hidden},
              {"layers", layers},
              {"rotation", rotation_name(rotation)},
              {"feature_frame", feature_frame_name(feature_frame)},
              {"feature_set", feature_set},
              {"frame_rate_hz", frame_rate_hz},
              {"mode", mode},
              {"root_output", root_output_name(root_output)},
              {"groups", groups},
              {"validation_fraction", validation_fraction},
              {"batch", batch},
              {"steps", steps},
              {"pose_iterations", pose_iterations},
              {"root_iterations", root_iterations},
              {"learning_rate", f(learning_rate)},
              {"final_learning_rate", f(final_learning_rate)},
              {"clip_norm", f(clip_norm)},
              {"warmup_frames", warmup_frames},
              {"root_input_noise", f(root_input_noise)},
              {"validate_every", validate_every},
              {"threads", threads},
              {"seed", seed}};
    // Written only when used, so configs without them keep their JSON (and their checkpoints).
    if (fk_weight != 0.f) j["fk_weight"] = f(fk_weight);
    if (velocity_weight != 0.f) j["velocity_weight"] = f(velocity_weight);
    if (fk_anchor != "Hips") j["fk_anchor"] = fk_anchor;
    if (target_clock != "target") j["target_clock"] = target_clock;
    if (input_scale != InputScale::kNone) j["input_scale"] = input_scale_name(input_scale);
    if (input_noise != 0.f) j["input_noise"] = f(input_noise);
    if (dropout != 0.f) j["dropout"] = f(dropout);
    return j.dump();
}

std::string trained_target_clock(const Model& model) {
    const json prov = json::parse(model.meta.provenance_json, nullptr, false);
    if (prov.is_object() && prov.contains("config") && prov["config"].is_object()) {
        const json& c = prov["config"];
        if (c.contains("target_clock") && c["target_clock"] == "operator") return "operator";
    }
    return "target";
}

namespace {

// A model of the configuration's kind, its networks not yet made.
Model untrained_model(const TrainConfig& cfg) {
    Model model;
    model.meta.frame_rate_hz = cfg.frame_rate_hz;
    model.meta.feature_frame = cfg.feature_frame;
    model.meta.rotation = cfg.rotation;
    model.meta.feature_set = cfg.feature_set;
    model.meta.mode = cfg.mode;
    model.meta.root_output = cfg.root_output;
    model.meta.input_scale = cfg.input_scale;
    model.skeleton = default_skeleton();
    return model;
}

// The training sequences of the configured groups' clips, split by clip into training and
// validation (deterministic shuffle); the matrices point into `seqs`.
struct ClipSplit {
    std::vector<TrainingSequence> seqs;
    std::vector<const Eigen::MatrixXf*> tr_f, tr_p, tr_r, va_f, va_p, va_r;
};

ClipSplit split_clips(const std::vector<DatasetClip>& clips, const TrainConfig& cfg, const ModelMetadata& meta,
                      TrainResult* res) {
    std::vector<int> eligible;
    for (int i = 0; i < int(clips.size()); ++i)
        if (cfg.groups.empty() || std::find(cfg.groups.begin(), cfg.groups.end(), clips[size_t(i)].group) != cfg.groups.end())
            eligible.push_back(i);
    if (eligible.empty()) throw std::invalid_argument("train: no clip of the configured groups in the dataset");
    TrainRng rng(cfg.seed);
    for (int i = int(eligible.size()) - 1; i > 0; --i) std::swap(eligible[size_t(i)], eligible[rng.below(uint64_t(i + 1))]);
    int n_val = int(std::lround(cfg.validation_fraction * double(eligible.size())));
    if (cfg.validation_fraction > 0 && n_val == 0 && eligible.size() >= 2) n_val = 1;
    ClipSplit d;
    for (int i : eligible) {
        const DatasetClip& c = clips[size_t(i)];
        const OperatorStyle* op = cfg.target_clock == "operator" ? operator_clock_of(c) : nullptr;
        if (!op) {
            d.seqs.push_back(make_training_sequence(meta, default_skeleton().height(), c));
            continue;
        }
        DatasetClip retimed = c;
        retimed.target = on_operator_clock(c.target, *op);
        d.seqs.push_back(make_training_sequence(meta, default_skeleton().height(), retimed));
    }
    for (size_t k = 0; k < d.seqs.size(); ++k) {
        const bool val = int(k) < n_val;
        (val ? d.va_f : d.tr_f).push_back(&d.seqs[k].features);
        (val ? d.va_p : d.tr_p).push_back(&d.seqs[k].pose);
        (val ? d.va_r : d.tr_r).push_back(&d.seqs[k].root);
        (val ? res->validation_frames : res->training_frames) += d.seqs[k].features.cols();
    }
    res->training_clips = int(d.tr_f.size());
    res->validation_clips = int(d.va_f.size());
    return d;
}

// What the model file records of how it was made: the caller's provenance, the configuration,
// the data sizes, the losses and the time.
std::string provenance(const std::string& provenance_json, const TrainConfig& cfg, const TrainResult& res) {
    json prov = json::object();
    if (!provenance_json.empty()) {
        prov = json::parse(provenance_json, nullptr, false);
        if (!prov.is_object()) throw std::invalid_argument("train: provenance is not a JSON object");
    }
    prov["config"] = json::parse(cfg.to_json());
    prov["training_clips"] = res.training_clips;
    prov["validation_clips"] = res.validation_clips;
    prov["training_frames"] = res.training_frames;
    prov["validation_frames"] = res.validation_frames;
    prov["pose_validation_loss"] = res.pose_validation_loss;
    prov["root_validation_loss"] = res.root_validation_loss;
    prov["train_seconds"] = std::round(res.seconds);
    return prov.dump();
}

// Throws unless `start` is a model of the configuration's kind and shape, so that its networks
// can go on training under it.
void check_start_model(const Model& start, const Model& fresh, const TrainConfig& cfg) {
    auto differ = [](const char* field, const std::string& config_value, const std::string& model_value) {
        throw std::invalid_argument(std::string("train: start model: ") + field + ": the config has " + config_value +
                                    ", the model " + model_value);
    };
    const ModelMetadata &a = fresh.meta, &b = start.meta;
    if (a.feature_set != b.feature_set) differ("feature_set", a.feature_set, b.feature_set);
    if (a.feature_frame != b.feature_frame)
        differ("feature_frame", feature_frame_name(a.feature_frame), feature_frame_name(b.feature_frame));
    if (a.rotation != b.rotation) differ("rotation", rotation_name(a.rotation), rotation_name(b.rotation));
    if (a.root_output != b.root_output) differ("root_output", root_output_name(a.root_output), root_output_name(b.root_output));
    if (a.input_scale != b.input_scale) differ("input_scale", input_scale_name(a.input_scale), input_scale_name(b.input_scale));
    for (const NetworkWeights* n : {&start.pose, &start.root}) {
        if (n->hidden_size() != cfg.hidden) differ("hidden", std::to_string(cfg.hidden), std::to_string(n->hidden_size()));
        if (int(n->lstm.size()) != cfg.layers) differ("layers", std::to_string(cfg.layers), std::to_string(n->lstm.size()));
    }
    if (start.skeleton.size() != fresh.skeleton.size())
        differ("skeleton", std::to_string(fresh.skeleton.size()) + " joints", std::to_string(start.skeleton.size()) + " joints");
}

}  // namespace

TrainResult train_model(const std::vector<DatasetClip>& clips, const TrainConfig& cfg, const std::string& checkpoint_path,
                        const std::string& provenance_json, const std::function<void(const TrainProgress&)>& progress,
                        const Model* start_model) {
    const auto start = std::chrono::steady_clock::now();
    Model model = untrained_model(cfg);
    if (start_model) check_start_model(*start_model, model, cfg);
    TrainResult res;
    const ClipSplit data = split_clips(clips, cfg, model.meta, &res);
    const auto& [seqs, tr_f, tr_p, tr_r, va_f, va_p, va_r] = data;

    const Eigen::MatrixXf all_f = concat_columns(tr_f), all_p = concat_columns(tr_p), all_r = concat_columns(tr_r);
    if (start_model) {  // the start's function, normalised for these data
        model.pose = start_model->pose;
        model.root = start_model->root;
        renormalise(model.pose, all_f, all_p);
        renormalise(model.root, all_p, all_r);
    } else {
        const int fd = feature_dims(cfg.feature_set), pd = pose_dims(cfg.rotation, model.skeleton.size());
        model.pose = init_network(fd, cfg.hidden, cfg.layers, pd, cfg.seed * 2 + 1);
        model.root = init_network(pd, cfg.hidden, cfg.layers, kRootDims, cfg.seed * 2 + 2);
        set_normalisation(model.pose, all_f, all_p);
        set_normalisation(model.root, all_p, all_r);
    }

    // The checkpoint belongs to this configuration and these data.
    std::string ckpt_key = cfg.to_json() + " frames=" + std::to_string(res.training_frames) + "+" +
                           std::to_string(res.validation_frames);
    if (start_model) ckpt_key += " start=" + model_fingerprint(*start_model);  // and to its start model
    NetState ps, rs;
    for (auto* p : {&ps, &rs}) {
        NetworkWeights& net = p == &ps ? model.pose : model.root;
        p->current = net;
        p->best = net;
        p->m = zeros_like(net);
        p->v = zeros_like(net);
    }
    int phase = 0;
    if (!checkpoint_path.empty() && load_checkpoint(checkpoint_path, ckpt_key, phase, ps, rs)) {
        copy_tensors(model.pose, ps.current);
        copy_tensors(model.root, rs.current);
    }
    auto save = [&](int ph) {
        if (!checkpoint_path.empty()) save_checkpoint(checkpoint_path, ckpt_key, ph, ps, rs);
    };
    if (phase == 0) {
        ExtraLosses extra;
        extra.fk_weight = cfg.fk_weight;
        extra.velocity_weight = cfg.velocity_weight;
        extra.skeleton = model.skeleton;
        extra.rotation = cfg.rotation;
        extra.fk_anchor = cfg.fk_anchor == "Hips" ? -1 : model.skeleton.index_of(cfg.fk_anchor);
        if (cfg.fk_anchor != "Hips" && extra.fk_anchor < 0)
            throw std::invalid_argument("training config: fk_anchor: expected a joint of the skeleton, found \"" +
                                        cfg.fk_anchor + "\"");
        const Eigen::VectorXf noise = model.pose.in_std * cfg.input_noise;
        train_network("pose", model.pose, ps, cfg.pose_iterations, cfg, tr_f, tr_p, va_f, va_p,
                      cfg.input_noise > 0 ? noise : Eigen::VectorXf(), extra, cfg.dropout,
                      cfg.seed * 7 + 1, [&](int) { save(0); }, progress);
        copy_tensors(ps.current, model.pose);
        phase = 1;
        save(1);
    } else {
        copy_tensors(model.pose, ps.best);
    }
    if (phase == 1) {
        const Eigen::VectorXf noise = model.root.in_std * cfg.root_input_noise;
        train_network("root", model.root, rs, cfg.root_iterations, cfg, tr_p, tr_r, va_p, va_r, noise, ExtraLosses{}, 0.f,
                      cfg.seed * 7 + 2, [&](int) { save(1); }, progress);
        copy_tensors(rs.current, model.root);
        save(2);
    } else {
        copy_tensors(model.root, rs.best);
    }
    res.pose_validation_loss = ps.best_val;
    res.root_validation_loss = rs.best_val;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    model.meta.provenance_json = provenance(provenance_json, cfg, res);
    res.model = std::move(model);
    return res;
}

Model mean_pose_model(const Model& trained) {
    Model m = trained;
    for (NetworkWeights* n : {&m.pose, &m.root}) {
        n->fc.weight.setZero();
        n->fc.bias.setZero();
    }
    m.meta.provenance_json = "{\"source\":\"mean_pose_model\"}";
    return m;
}

}  // namespace intentbody
