#include "support/script_check.h"

#include <cmath>

namespace testing_support {

using intentbody::Recording;
using intentbody::TrackingSample;

Recording make_script() {
    Recording rec;
    rec.comments = {"source=test_layer_app script"};
    for (int i = 0; i <= 540; ++i) {
        const double t = i / 90.0;
        const float a = float(t);
        TrackingSample s;
        s.t = t;
        s.head.position = {0.1f * std::sin(a), 1.2f + 0.02f * std::sin(2 * a), -0.05f * std::cos(a)};
        s.head.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.5f * std::sin(0.8f * a), Eigen::Vector3f::UnitY()) *
                                                Eigen::AngleAxisf(0.2f * std::sin(1.1f * a), Eigen::Vector3f::UnitX()));
        s.left.position = {-0.3f + 0.1f * std::cos(2 * a), 0.9f + 0.15f * std::sin(2 * a), -0.35f};
        s.left.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.6f * std::sin(a), Eigen::Vector3f::UnitZ()));
        s.right.position = {0.3f + 0.1f * std::sin(3 * a), 1.0f, -0.3f - 0.1f * std::cos(a)};
        s.right.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.7f * std::cos(a), Eigen::Vector3f::UnitX()));
        s.flags = (t >= 1.0 && t < 1.5) ? (intentbody::kHeadValid | intentbody::kRightValid) : intentbody::kAllValid;
        rec.samples.push_back(s);
    }
    return rec;
}

TrackingSample script_at(const Recording& rec, double t) {
    const auto& v = rec.samples;
    size_t i = 0;
    while (i + 1 < v.size() && v[i + 1].t <= t) ++i;
    if (i + 1 >= v.size()) return v.back();
    const auto& a = v[i];
    const auto& b = v[i + 1];
    const float w = float((t - a.t) / (b.t - a.t));
    TrackingSample s;
    s.t = t;
    s.flags = a.flags & b.flags;
    auto mix = [w](const intentbody::Pose& p, const intentbody::Pose& q) {
        intentbody::Pose r;
        r.position = p.position + w * (q.position - p.position);
        r.orientation = p.orientation.slerp(w, q.orientation);
        return r;
    };
    s.head = mix(a.head, b.head);
    s.left = mix(a.left, b.left);
    s.right = mix(a.right, b.right);
    return s;
}

double angle_deg(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
    return a.angularDistance(b) * 180.0 / M_PI;
}

Agreement compare_recording(const Recording& rec, const Recording& script, const std::vector<long long>& times,
                            long long script_zero) {
    Agreement a;
    long long origin = -1;
    for (const auto& c : rec.comments)
        if (c.rfind("xr_time_origin_ns=", 0) == 0) origin = std::stoll(c.substr(18));
    if (origin < 0 || times.empty()) {
        a.first_problem = "no xr_time_origin_ns comment or no frame times";
        return a;
    }
    size_t k = 0;
    TrackingSample last_good;
    for (const TrackingSample& s : rec.samples) {
        ++a.samples;
        const double approx = double(origin) + s.t * 1e9;
        while (k + 1 < times.size() && std::abs(double(times[k + 1]) - approx) < std::abs(double(times[k]) - approx)) ++k;
        if (std::abs(double(times[k]) - approx) > 2e3) {
            ++a.off_frame;
            continue;
        }
        const double t = double(times[k] - script_zero) * 1e-9;
        const TrackingSample e = script_at(script, t);
        if (s.flags != e.flags) {
            ++a.flag_mismatches;
            if (a.first_problem.empty())
                a.first_problem = "flags " + std::to_string(s.flags) + " != " + std::to_string(e.flags) + " at t=" + std::to_string(t);
        }
        const intentbody::Pose* got[3] = {&s.head, &s.left, &s.right};
        const intentbody::Pose* want[3] = {&e.head, &e.left, &e.right};
        for (int p = 0; p < 3; ++p) {
            if (!(e.flags & s.flags & (1u << p))) continue;
            a.max_mm = std::max(a.max_mm, 1000.0 * double((got[p]->position - want[p]->position).norm()));
            a.max_deg = std::max(a.max_deg, angle_deg(got[p]->orientation, want[p]->orientation));
        }
        if (!(s.flags & intentbody::kLeftValid)) {
            ++a.untracked_left;
            if ((s.left.position - last_good.left.position).norm() > 1e-6f) ++a.last_good_broken;
        } else {
            last_good = s;
        }
    }
    return a;
}

}  // namespace testing_support
