#include "evaluation/eval.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "estimator/features.h"
#include "estimator/ik_body.h"
#include "estimator/resampler.h"
#include "evaluation/metrics.h"
#include "motion/target_placement.h"

namespace intentbody {
namespace {

void accumulate(EvalMetrics& into, const EvalMetrics& m) {
    const double a = double(into.frames), b = double(m.frames), n = a + b;
    if (n <= 0) return;
    auto mix = [&](double& x, double y) { x = (x * a + y * b) / n; };
    mix(into.mpjpe_cm, m.mpjpe_cm);
    mix(into.mpjpe_root_relative_cm, m.mpjpe_root_relative_cm);
    mix(into.mpjre_deg, m.mpjre_deg);
    mix(into.mpjve_cm_s, m.mpjve_cm_s);
    mix(into.hand_error_cm, m.hand_error_cm);
    mix(into.upper_body_cm, m.upper_body_cm);
    mix(into.lower_body_cm, m.lower_body_cm);
    mix(into.jitter, m.jitter);
    mix(into.jitter_gt, m.jitter_gt);
    mix(into.foot_sliding_cm_s, m.foot_sliding_cm_s);
    mix(into.foot_sliding_gt_cm_s, m.foot_sliding_gt_cm_s);
    const double sa = double(into.still_frames), sb = double(m.still_frames);
    if (sa + sb > 0) {
        into.still_drift_mean_cm = (into.still_drift_mean_cm * sa + m.still_drift_mean_cm * sb) / (sa + sb);
        into.still_lift_mean_cm = (into.still_lift_mean_cm * sa + m.still_lift_mean_cm * sb) / (sa + sb);
    }
    into.still_frames += m.still_frames;
    into.still_drift_cm = std::max(into.still_drift_cm, m.still_drift_cm);
    into.still_lift_cm = std::max(into.still_lift_cm, m.still_lift_cm);
    into.frames += m.frames;
    into.clips += m.clips;
}

nlohmann::json metrics_json(const EvalMetrics& m) {
    return {{"frames", m.frames},
            {"clips", m.clips},
            {"mpjpe_cm", m.mpjpe_cm},
            {"mpjpe_root_relative_cm", m.mpjpe_root_relative_cm},
            {"mpjre_deg", m.mpjre_deg},
            {"mpjve_cm_s", m.mpjve_cm_s},
            {"hand_error_cm", m.hand_error_cm},
            {"upper_body_cm", m.upper_body_cm},
            {"lower_body_cm", m.lower_body_cm},
            {"jitter", m.jitter},
            {"jitter_gt", m.jitter_gt},
            {"foot_sliding_cm_s", m.foot_sliding_cm_s},
            {"foot_sliding_gt_cm_s", m.foot_sliding_gt_cm_s},
            {"still_frames", m.still_frames},
            {"still_drift_cm", m.still_drift_cm},
            {"still_lift_cm", m.still_lift_cm},
            {"still_drift_mean_cm", m.still_drift_mean_cm},
            {"still_lift_mean_cm", m.still_lift_mean_cm}};
}

}  // namespace

ClipEval evaluate_clip(const Model& model, const DatasetClip& clip, const EvalOptions& options) {
    const Skeleton& sk = clip.target.skeleton;
    const int J = sk.size();
    if (J != model.skeleton.size() || sk.parents != model.skeleton.parents)
        throw std::invalid_argument("clip '" + clip.name + "': target skeleton (" + std::to_string(J) +
                                    " joints) is not the model's joint layout (" +
                                    std::to_string(model.skeleton.size()) + " joints)");
    if (clip.input.samples.empty() || clip.target.num_frames() == 0)
        throw std::invalid_argument("clip '" + clip.name + "': empty input recording or target");
    EstimatorOptions eo = options.estimator;
    eo.seated = !target_in_room_frame(clip);
    if (options.scale_to_target) {
        eo.user_height_m = sk.height() * options.height_factor;
        eo.input_height_m = tracked_height_m(clip) * options.height_factor;  // a seated operator's own, not the target's
    }
    Estimator est(model, eo);
    // The IK peer: the estimator's resampler and user-sized skeleton, the body from IkBody.
    const float ik_scale = eo.user_height_m > 0.f ? eo.user_height_m / model.skeleton.height() : 1.f;
    IkBodyOptions ik_options;
    ik_options.elbow_from_hand = eo.elbow_from_hand;
    IkBody ik(model.skeleton.scaled(ik_scale), ik_scale, ik_options);
    Resampler ik_resampler(model.meta.frame_rate_hz, eo.resampler);
    std::vector<ResampledSample> resampled(size_t(Resampler::kMaxOutputsPerPush));
    const float ik_dt = float(1.0 / model.meta.frame_rate_hz);
    auto push_all = [&](const TrackingSample& s, BodyFrame* out) {
        if (!options.ik_peer) return est.push_all(s, out);
        const int n = ik_resampler.push(s, resampled.data());
        for (int i = 0; i < n; ++i) {
            if (resampled[size_t(i)].restart) ik.reset();
            ik.solve(resampled[size_t(i)].sample, ik_dt, out + i);
        }
        return n;
    };

    // The first seat frame, computed as the estimator computes it, places the target.
    std::vector<double> times;  // model frames of the recording (features_for_recording); then the scored ones
    std::vector<SeatFrame> seats;
    features_for_recording(model.meta, clip.input.samples, &times, &seats);
    if (seats.empty()) throw std::invalid_argument("clip '" + clip.name + "': the recording yields no model frame");
    const TargetPlacement place = placement_for(clip, seats[0]);
    const double t0 = clip.input.samples.front().t;
    times.clear();

    JointSequence pred, gt;
    pred.joints = gt.joints = J;
    pred.fps = gt.fps = model.meta.frame_rate_hz;
    std::vector<Eigen::Quaternionf> local(static_cast<size_t>(J)), world_q(static_cast<size_t>(J));
    std::vector<Eigen::Vector3f> world_p(static_cast<size_t>(J));
    std::vector<BodyFrame> frames(size_t(Estimator::kMaxFramesPerPush));
    for (const TrackingSample& s : clip.input.samples) {
        const int produced = push_all(s, frames.data());
        for (int i = 0; i < produced; ++i) {
            const BodyFrame& frame = frames[size_t(i)];
            if (!frame.valid) continue;
            for (int j = 0; j < J; ++j) {
                pred.positions.push_back(frame.positions[size_t(j)]);
                const int p = sk.parents[size_t(j)];
                pred.rotations.push_back(p < 0 ? frame.orientations[size_t(j)]
                                               : (frame.orientations[size_t(p)].conjugate() * frame.orientations[size_t(j)])
                                                     .normalized());
            }
            Eigen::Vector3f hips;
            sample_clip(clip.target, frame.t - t0, local.data(), &hips);
            hips = place.apply(hips);
            local[0] = place.apply(local[0]);
            forward_kinematics(sk, local.data(), hips, world_p.data(), world_q.data());
            for (int j = 0; j < J; ++j) {
                gt.positions.push_back(world_p[size_t(j)]);
                gt.rotations.push_back(local[size_t(j)]);
            }
            ++pred.frames;
            ++gt.frames;
            if (options.keep_sequences) times.push_back(frame.t);
        }
    }
    if (pred.frames == 0) throw std::invalid_argument("clip '" + clip.name + "': the estimator produced no frame");
    ClipEval r{clip.name, clip.operator_id, clip.label, clip.group, {}};
    EvalMetrics& m = r.metrics;
    m.frames = pred.frames;
    m.clips = 1;
    m.mpjpe_cm = mpjpe_cm(pred, gt);
    m.mpjpe_root_relative_cm = mpjpe_root_relative_cm(pred, gt, kHips);
    m.mpjre_deg = mpjre_deg(pred, gt);
    m.mpjve_cm_s = pred.frames > 1 ? mpjve_cm_s(pred, gt) : 0.0;
    m.hand_error_cm = joint_error_cm(pred, gt, {kLeftHand, kRightHand});
    std::vector<int> upper, lower;
    for (int j = 0; j < J; ++j) (j == kHips || j >= kLeftUpLeg ? lower : upper).push_back(j);
    m.upper_body_cm = joint_error_cm(pred, gt, upper);
    m.lower_body_cm = joint_error_cm(pred, gt, lower);
    m.jitter = pred.frames > 3 ? intentbody::jitter(pred) : 0.0;
    m.jitter_gt = gt.frames > 3 ? intentbody::jitter(gt) : 0.0;
    const std::vector<int> feet = {kLeftToeBase, kRightToeBase};
    m.foot_sliding_cm_s = foot_sliding_cm_s(pred, feet);
    m.foot_sliding_gt_cm_s = foot_sliding_cm_s(gt, feet);
    StillStanceOptions so;
    so.head = kHead;
    so.feet = {{kLeftFoot, kLeftToeBase}, {kRightFoot, kRightToeBase}};
    so.settle_s = kStillSettleSeconds;
    const StillStance still = still_stance(pred, gt, so);
    m.still_frames = still.frames;
    m.still_drift_cm = m.still_drift_mean_cm = still.drift_cm;
    m.still_lift_cm = m.still_lift_mean_cm = still.lift_cm;
    if (options.keep_sequences) {
        r.estimate = std::move(pred);
        r.truth = std::move(gt);
        r.times = std::move(times);
    }
    return r;
}

EvalReport evaluate(const Model& model, const std::vector<DatasetClip>& clips, const EvalOptions& options) {
    EvalReport rep;
    for (const DatasetClip& c : clips) {
        rep.clips.push_back(evaluate_clip(model, c, options));
        ClipEval& e = rep.clips.back();
        if (options.on_clip) {
            options.on_clip(c, e);
            e.estimate = e.truth = JointSequence{};
            e.times = {};
        }
        accumulate(rep.overall, e.metrics);
        accumulate(rep.by_group[e.group], e.metrics);
        accumulate(rep.by_label[e.label], e.metrics);
        accumulate(rep.by_operator[e.operator_id], e.metrics);
    }
    return rep;
}

std::string report_json(const EvalReport& r) {
    nlohmann::json j = metrics_json(r.overall);
    auto section = [](const std::map<std::string, EvalMetrics>& m) {
        nlohmann::json o = nlohmann::json::object();
        for (const auto& [k, v] : m) o[k] = metrics_json(v);
        return o;
    };
    j["groups"] = section(r.by_group);
    j["labels"] = section(r.by_label);
    j["operators"] = section(r.by_operator);
    nlohmann::json clips = nlohmann::json::array();
    for (const ClipEval& c : r.clips) {
        nlohmann::json e = metrics_json(c.metrics);
        e["name"] = c.name;
        e["operator"] = c.operator_id;
        e["label"] = c.label;
        e["group"] = c.group;
        clips.push_back(e);
    }
    j["per_clip"] = clips;
    return j.dump(1);
}

std::string report_table(const EvalReport& r) {
    std::string out;
    char line[256];
    auto add = [&](const char* fmt, auto... args) {
        std::snprintf(line, sizeof line, fmt, args...);
        out += line;
    };
    // Per-label MPJPE split by group: the published Table 1 layout.
    std::map<std::string, std::map<std::string, EvalMetrics>> cell;  // label -> group -> metrics
    std::set<std::string> groups;
    for (const ClipEval& c : r.clips) {
        accumulate(cell[c.label][c.group], c.metrics);
        groups.insert(c.group);
    }
    add("MPJPE (cm) per motion class\n%-24s", "motion");
    for (const auto& g : groups) add(" %10s", g.c_str());
    add(" %10s\n", "all");
    for (const auto& [label, by_g] : cell) {
        add("%-24s", label.c_str());
        for (const auto& g : groups) {
            auto it = by_g.find(g);
            if (it == by_g.end()) add(" %10s", "-");
            else add(" %10.2f", it->second.mpjpe_cm);
        }
        add(" %10.2f\n", r.by_label.at(label).mpjpe_cm);
    }
    add("%-24s", "all motions");
    for (const auto& g : groups) add(" %10.2f", r.by_group.at(g).mpjpe_cm);
    add(" %10.2f\n\n", r.overall.mpjpe_cm);

    add("%-12s %8s %6s %8s %8s %8s %8s %8s %8s %9s %9s %8s %8s %8s %7s %7s %7s %7s\n", "group", "frames", "clips",
        "MPJPE", "rootrel", "upper", "lower", "MPJRE", "hands", "jitter", "jitterGT", "slide", "slideGT", "still",
        "drift", "lift", "driftAv", "liftAv");
    auto row = [&](const std::string& name, const EvalMetrics& m) {
        add("%-12s %8lld %6d %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %9.1f %9.1f %8.2f %8.2f %8lld %7.2f %7.2f %7.2f %7.2f\n",
            name.c_str(), m.frames, m.clips, m.mpjpe_cm, m.mpjpe_root_relative_cm, m.upper_body_cm, m.lower_body_cm,
            m.mpjre_deg, m.hand_error_cm, m.jitter, m.jitter_gt, m.foot_sliding_cm_s, m.foot_sliding_gt_cm_s,
            m.still_frames, m.still_drift_cm, m.still_lift_cm, m.still_drift_mean_cm, m.still_lift_mean_cm);
    };
    for (const auto& [g, m] : r.by_group) row(g, m);
    row("all", r.overall);
    add("\nper operator\n");
    for (const auto& [op, m] : r.by_operator) row(op, m);
    add("\n(cm; upper = Spine to the hands, lower = Hips and legs; MPJRE deg; jitter m/s^3; foot sliding cm/s; GT = the target's own value;\n");
    add(" still = frames after a clip's first 0.5 s where the true feet are planted and the true head slower than 5 cm/s;\n drift / lift = the");
    add(" avatar's largest ankle/toe drift (horizontal) / lift (vertical) over such an interval, worst clip, cm;\n");
    add(" driftAv / liftAv = the same, mean over clips weighted by still frames)\n");
    return out;
}

}  // namespace intentbody
