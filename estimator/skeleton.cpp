#include "estimator/skeleton.h"

#include <cmath>
#include <stdexcept>

namespace intentbody {

int Skeleton::index_of(std::string_view name) const {
    for (int i = 0; i < size(); ++i)
        if (names[i] == name) return i;
    return -1;
}

std::vector<Eigen::Vector3f> rest_positions(const Skeleton& s) {
    std::vector<Eigen::Vector3f> p(s.size());
    for (int j = 0; j < s.size(); ++j)
        p[j] = s.parents[j] < 0 ? s.offsets[j] : Eigen::Vector3f(p[s.parents[j]] + s.offsets[j]);
    return p;
}

float Skeleton::height() const {
    float top = 0.f;
    for (const auto& p : rest_positions(*this)) top = std::max(top, p.y());
    return top;
}

Skeleton Skeleton::scaled(float factor) const {
    Skeleton out = *this;
    for (auto& o : out.offsets) o *= factor;
    return out;
}

void Skeleton::validate() const {
    if (names.empty()) throw std::invalid_argument("skeleton: no joints");
    if (parents.size() != names.size() || offsets.size() != names.size())
        throw std::invalid_argument("skeleton: names (" + std::to_string(names.size()) + "), parents (" +
                                    std::to_string(parents.size()) + ") and offsets (" +
                                    std::to_string(offsets.size()) + ") differ in length");
    for (int j = 0; j < size(); ++j) {
        if (j == 0 ? parents[j] != -1 : (parents[j] < 0 || parents[j] >= j))
            throw std::invalid_argument("skeleton: joint " + std::to_string(j) + " '" + names[j] + "' has parent " +
                                        std::to_string(parents[j]) + ", expected " +
                                        (j == 0 ? std::string("-1 (root)") : "0.." + std::to_string(j - 1)));
        if (!offsets[j].allFinite())
            throw std::invalid_argument("skeleton: joint '" + names[j] + "' has a non-finite offset");
        for (int k = 0; k < j; ++k)
            if (names[k] == names[j]) throw std::invalid_argument("skeleton: joint name '" + names[j] + "' repeats");
    }
}

const Skeleton& default_skeleton() {
    static const Skeleton s = [] {
        Skeleton k;
        auto add = [&k](const char* name, int parent, float x, float y, float z) {
            k.names.emplace_back(name);
            k.parents.push_back(parent);
            k.offsets.emplace_back(x, y, z);
        };
        add("Hips", -1, 0.f, 0.95f, 0.f);
        add("Spine", kHips, 0.f, 0.10f, 0.f);
        add("Spine1", kSpine, 0.f, 0.12f, 0.f);
        add("Spine2", kSpine1, 0.f, 0.12f, 0.f);
        add("Neck", kSpine2, 0.f, 0.14f, 0.f);
        add("Head", kNeck, 0.f, 0.10f, 0.f);
        add("HeadTop_End", kHead, 0.f, 0.22f, 0.f);
        add("LeftShoulder", kSpine2, -0.06f, 0.10f, 0.f);
        add("LeftArm", kLeftShoulder, -0.12f, 0.f, 0.f);
        add("LeftForeArm", kLeftArm, -0.28f, 0.f, 0.f);
        add("LeftHand", kLeftForeArm, -0.26f, 0.f, 0.f);
        add("RightShoulder", kSpine2, 0.06f, 0.10f, 0.f);
        add("RightArm", kRightShoulder, 0.12f, 0.f, 0.f);
        add("RightForeArm", kRightArm, 0.28f, 0.f, 0.f);
        add("RightHand", kRightForeArm, 0.26f, 0.f, 0.f);
        add("LeftUpLeg", kHips, -0.09f, -0.05f, 0.f);
        add("LeftLeg", kLeftUpLeg, 0.f, -0.43f, 0.f);
        add("LeftFoot", kLeftLeg, 0.f, -0.40f, 0.f);
        add("LeftToeBase", kLeftFoot, 0.f, -0.05f, -0.13f);
        add("LeftToe_End", kLeftToeBase, 0.f, -0.02f, -0.06f);
        add("RightUpLeg", kHips, 0.09f, -0.05f, 0.f);
        add("RightLeg", kRightUpLeg, 0.f, -0.43f, 0.f);
        add("RightFoot", kRightLeg, 0.f, -0.40f, 0.f);
        add("RightToeBase", kRightFoot, 0.f, -0.05f, -0.13f);
        add("RightToe_End", kRightToeBase, 0.f, -0.02f, -0.06f);
        k.validate();
        return k;
    }();
    return s;
}

void forward_kinematics(const Skeleton& s, const Eigen::Quaternionf* local, const Eigen::Vector3f& root_position,
                        Eigen::Vector3f* out_p, Eigen::Quaternionf* out_q) {
    const int n = s.size();
    for (int j = 0; j < n; ++j) {
        const int p = s.parents[j];
        if (p < 0) {
            out_p[j] = root_position;
            out_q[j] = local[j];
        } else {
            out_p[j] = out_p[p] + out_q[p] * s.offsets[j];
            out_q[j] = out_q[p] * local[j];
        }
    }
}

bool same_skeleton(const Skeleton& a, const Skeleton& b) {
    if (a.size() != b.size()) return false;
    for (int j = 0; j < a.size(); ++j)
        if (a.parents[size_t(j)] != b.parents[size_t(j)] || (a.offsets[size_t(j)] - b.offsets[size_t(j)]).norm() > 1e-5f) return false;
    return true;
}

}  // namespace intentbody
