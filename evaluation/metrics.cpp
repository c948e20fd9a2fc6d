#include "evaluation/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <numbers>

#include "estimator/rotation.h"

namespace intentbody {
namespace {

void check_one(const JointSequence& s) {
    if (s.frames < 0 || s.joints < 0 || s.positions.size() != size_t(s.frames) * size_t(s.joints))
        throw std::invalid_argument("metrics: positions: expected frames * joints = " + std::to_string(s.frames) + " * " +
                                    std::to_string(s.joints) + " entries, found " + std::to_string(s.positions.size()));
}

void check_pair(const JointSequence& a, const JointSequence& b, bool rotations = false) {
    if (a.frames != b.frames || a.joints != b.joints)
        throw std::invalid_argument("metrics: sequences differ: " + std::to_string(a.frames) + "x" +
                                    std::to_string(a.joints) + " vs " + std::to_string(b.frames) + "x" +
                                    std::to_string(b.joints) + " (frames x joints)");
    const size_t n = size_t(a.frames) * size_t(a.joints);
    if (a.positions.size() != n || b.positions.size() != n)
        throw std::invalid_argument("metrics: positions: expected frames * joints = " + std::to_string(n) + " entries");
    if (rotations && (a.rotations.size() != n || b.rotations.size() != n))
        throw std::invalid_argument("metrics: rotations: expected frames * joints = " + std::to_string(n) + " entries");
}

const Eigen::Vector3f& at(const JointSequence& s, int f, int j) { return s.positions[size_t(f) * size_t(s.joints) + size_t(j)]; }

}  // namespace

double mpjpe_cm(const JointSequence& p, const JointSequence& g) {
    check_pair(p, g);
    double sum = 0;
    for (size_t i = 0; i < p.positions.size(); ++i) sum += (p.positions[i] - g.positions[i]).norm();
    return p.positions.empty() ? 0.0 : 100.0 * sum / double(p.positions.size());
}

double mpjpe_root_relative_cm(const JointSequence& p, const JointSequence& g, int root) {
    check_pair(p, g);
    double sum = 0;
    for (int f = 0; f < p.frames; ++f)
        for (int j = 0; j < p.joints; ++j)
            sum += ((at(p, f, j) - at(p, f, root)) - (at(g, f, j) - at(g, f, root))).norm();
    return p.positions.empty() ? 0.0 : 100.0 * sum / double(p.positions.size());
}

double mpjre_deg(const JointSequence& p, const JointSequence& g) {
    check_pair(p, g, true);
    double sum = 0;
    for (size_t i = 0; i < p.rotations.size(); ++i) {
        const Eigen::Vector3d d = (axis_angle_from_quat(g.rotations[i].cast<double>()) -
                                   axis_angle_from_quat(p.rotations[i].cast<double>()));
        for (int a = 0; a < 3; ++a) {
            double v = d[a];
            if (v > std::numbers::pi) v -= 2 * std::numbers::pi;
            if (v < -std::numbers::pi) v += 2 * std::numbers::pi;
            sum += std::abs(v);
        }
    }
    return p.rotations.empty() ? 0.0 : sum / double(3 * p.rotations.size()) * 180.0 / std::numbers::pi;
}

double mpjve_cm_s(const JointSequence& p, const JointSequence& g) {
    check_pair(p, g);
    double sum = 0;
    size_t n = 0;
    for (int f = 0; f + 1 < p.frames; ++f)
        for (int j = 0; j < p.joints; ++j, ++n)
            sum += ((at(p, f + 1, j) - at(p, f, j)) - (at(g, f + 1, j) - at(g, f, j))).norm() * p.fps;
    return n ? 100.0 * sum / double(n) : 0.0;
}

double jitter(const JointSequence& s) {
    check_one(s);
    double sum = 0;
    size_t n = 0;
    const double fps3 = s.fps * s.fps * s.fps;
    for (int f = 0; f + 3 < s.frames; ++f)
        for (int j = 0; j < s.joints; ++j, ++n)
            sum += (at(s, f + 3, j) - 3.f * at(s, f + 2, j) + 3.f * at(s, f + 1, j) - at(s, f, j)).norm() * fps3;
    return n ? sum / double(n) : 0.0;
}

double joint_error_cm(const JointSequence& p, const JointSequence& g, const std::vector<int>& joints) {
    check_pair(p, g);
    double sum = 0;
    size_t n = 0;
    for (int f = 0; f < p.frames; ++f)
        for (int j : joints) {
            if (j < 0 || j >= p.joints) throw std::invalid_argument("metrics: joint index " + std::to_string(j) + " out of range");
            sum += (at(p, f, j) - at(g, f, j)).norm();
            ++n;
        }
    return n ? 100.0 * sum / double(n) : 0.0;
}

double foot_sliding_cm_s(const JointSequence& s, const std::vector<int>& feet, float contact_height_m) {
    check_one(s);
    double sum = 0;
    size_t n = 0;
    for (int j : feet) {
        if (j < 0 || j >= s.joints) throw std::invalid_argument("metrics: joint index " + std::to_string(j) + " out of range");
        for (int f = 0; f + 1 < s.frames; ++f) {
            const Eigen::Vector3f& a = at(s, f, j);
            const Eigen::Vector3f& b = at(s, f + 1, j);
            if (a.y() >= contact_height_m || b.y() >= contact_height_m) continue;
            sum += std::hypot(double(b.x() - a.x()), double(b.z() - a.z())) * s.fps;
            ++n;
        }
    }
    return n ? 100.0 * sum / double(n) : 0.0;
}

StillStance still_stance(const JointSequence& p, const JointSequence& g, const StillStanceOptions& o) {
    check_pair(p, g);
    auto check_joint = [&](int j) {
        if (j < 0 || j >= p.joints) throw std::invalid_argument("metrics: still stance: joint index " + std::to_string(j) + " out of range");
    };
    check_joint(o.head);
    if (o.feet.empty()) throw std::invalid_argument("metrics: still stance: feet: expected at least one foot, found none");
    for (const StillStanceFoot& f : o.feet) {
        check_joint(f.ankle);
        check_joint(f.toe);
    }
    // Speed of joint j of the truth at frame f (backward difference; forward at frame 0).
    auto speed = [&](int f, int j, bool horizontal) {
        if (g.frames < 2) return 0.0;
        const int a = f > 0 ? f - 1 : 0, b = f > 0 ? f : 1;
        Eigen::Vector3f d = at(g, b, j) - at(g, a, j);
        if (horizontal) d.y() = 0.f;
        return double(d.norm()) * g.fps;
    };
    auto still = [&](int f) {
        if (double(f) < double(o.settle_s) * g.fps) return false;
        if (!(speed(f, o.head, false) < o.head_speed_m_s)) return false;
        for (const StillStanceFoot& ft : o.feet)
            if (!(at(g, f, ft.ankle).y() < o.ankle_height_m) || !(at(g, f, ft.toe).y() < o.toe_height_m) ||
                !(speed(f, ft.ankle, true) < o.foot_speed_m_s) || !(speed(f, ft.toe, true) < o.foot_speed_m_s))
                return false;
        return true;
    };
    StillStance r;
    int start = -1;
    for (int f = 0; f < p.frames; ++f) {
        if (!still(f)) {
            start = -1;
            continue;
        }
        if (start < 0) {
            start = f;
            ++r.intervals;
        }
        ++r.frames;
        for (const StillStanceFoot& ft : o.feet)
            for (int j : {ft.ankle, ft.toe}) {
                const Eigen::Vector3f d = at(p, f, j) - at(p, start, j);
                r.drift_cm = std::max(r.drift_cm, 100.0 * std::hypot(double(d.x()), double(d.z())));
                r.lift_cm = std::max(r.lift_cm, 100.0 * double(d.y()));
            }
    }
    return r;
}

}  // namespace intentbody
