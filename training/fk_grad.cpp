#include "training/fk_grad.h"

#include <cmath>

#include "estimator/pose_codec.h"
#include "estimator/rotation.h"

namespace intentbody {
namespace {

Eigen::Matrix3f skew(const Eigen::Vector3f& v) {
    Eigen::Matrix3f m;
    m << 0.f, -v.z(), v.y(), v.z(), 0.f, -v.x(), -v.y(), v.x(), 0.f;
    return m;
}

// (1 - cos t)/t^2 and (t - sin t)/t^3, in double: both cancel badly near 0, so below 0.05 rad
// their Taylor series (truncation error < 1e-13) replace them.
void left_jacobian_coefficients(double t, double& a, double& b) {
    if (t < 0.05) {
        const double t2 = t * t;
        a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
        b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    } else {
        a = (1.0 - std::cos(t)) / (t * t);
        b = (t - std::sin(t)) / (t * t * t);
    }
}

}  // namespace

Eigen::Matrix3f so3_left_jacobian(const Eigen::Vector3f& v) {
    double a, b;
    left_jacobian_coefficients(double(v.norm()), a, b);
    const Eigen::Matrix3f k = skew(v);
    return Eigen::Matrix3f::Identity() + float(a) * k + float(b) * (k * k);
}

PoseFk::PoseFk(const Skeleton& skeleton, RotationRep rep)
    : rep_(rep), dims_(intentbody::pose_dims(rep, skeleton.size())), parents_(skeleton.parents),
      offsets_(skeleton.offsets) {
    skeleton.validate();
    const size_t n = parents_.size();
    local_.resize(n);
    world_.resize(n);
    pos_.resize(n);
    sum_g_.resize(n);
    sum_m_.resize(n);
    valid_.resize(n);
    norm_a_.resize(n);
    norm_b_.resize(n);
    dot_ab_.resize(n);
    axis_angle_.resize(n);
}

void PoseFk::forward(const float* pose, float* positions) {
    const int n = joints();
    for (int j = 0; j < n; ++j) {
        Eigen::Matrix3f& q = local_[size_t(j)];
        q.setIdentity();
        valid_[size_t(j)] = 0;
        if (rep_ == RotationRep::kSixD) {
            // Exactly quat_from_sixd's Gram-Schmidt, kept as a matrix.
            const Eigen::Map<const Eigen::Matrix<float, 6, 1>> d(pose + 6 * j);
            if (d.allFinite()) {
                const Eigen::Vector3f a0 = d.head<3>(), b0 = d.tail<3>();
                const float na = a0.norm();
                if (na > 1e-8f) {
                    const Eigen::Vector3f a = a0 / na;
                    const Eigen::Vector3f bt = b0 - a * a.dot(b0);
                    const float nb = bt.norm();
                    if (nb > 1e-8f) {
                        const Eigen::Vector3f b = bt / nb;
                        q.col(0) = a;
                        q.col(1) = b;
                        q.col(2) = a.cross(b);
                        norm_a_[size_t(j)] = na;
                        norm_b_[size_t(j)] = nb;
                        dot_ab_[size_t(j)] = a.dot(b0);
                        valid_[size_t(j)] = 1;
                    }
                }
            }
        } else {
            const Eigen::Map<const Eigen::Vector3f> v(pose + 3 * j);
            if (v.allFinite()) {
                axis_angle_[size_t(j)] = v;
                q = quat_from_axis_angle(Eigen::Vector3f(v)).toRotationMatrix();
                valid_[size_t(j)] = 1;
            }
        }
        const int p = parents_[size_t(j)];
        if (p < 0) {
            pos_[size_t(j)].setZero();
            world_[size_t(j)] = q;
        } else {
            pos_[size_t(j)] = pos_[size_t(p)] + world_[size_t(p)] * offsets_[size_t(j)];
            world_[size_t(j)] = world_[size_t(p)] * q;
        }
        Eigen::Map<Eigen::Vector3f>(positions + 3 * j) = pos_[size_t(j)];
    }
}

void PoseFk::backward(const float* dl_dp, float* dl_dpose) {
    const int n = joints();
    for (int j = 0; j < n; ++j) {
        const Eigen::Map<const Eigen::Vector3f> g(dl_dp + 3 * j);
        sum_g_[size_t(j)] = g;
        sum_m_[size_t(j)] = pos_[size_t(j)].cross(g);
    }
    // Subtree sums: children come after their parents, so one reverse pass completes each.
    for (int j = n - 1; j > 0; --j) {
        const int p = parents_[size_t(j)];
        sum_g_[size_t(p)] += sum_g_[size_t(j)];
        sum_m_[size_t(p)] += sum_m_[size_t(j)];
    }
    for (int a = 0; a < n; ++a) {
        if (!valid_[size_t(a)]) continue;
        const int p = parents_[size_t(a)];
        const Eigen::Vector3f s = sum_m_[size_t(a)] - pos_[size_t(a)].cross(sum_g_[size_t(a)]);
        const Eigen::Vector3f tau = p < 0 ? s : Eigen::Vector3f(world_[size_t(p)].transpose() * s);
        float* out = dl_dpose + pose_stride() * a;
        if (rep_ == RotationRep::kSixD) {
            // G = 1/2 [tau]x Q back through c = a x b, b = b~/|b~|, b~ = b0 - a (a.b0), a = a0/|a0|.
            const Eigen::Matrix3f& q = local_[size_t(a)];
            const Eigen::Matrix3f G = 0.5f * skew(tau) * q;
            const Eigen::Vector3f ah = q.col(0), bh = q.col(1);
            const float ab0 = dot_ab_[size_t(a)];
            const Eigen::Vector3f b0 = norm_b_[size_t(a)] * bh + ab0 * ah;
            const Eigen::Vector3f gb = G.col(1) + G.col(2).cross(ah);
            const Eigen::Vector3f gbt = (gb - bh * bh.dot(gb)) / norm_b_[size_t(a)];
            const Eigen::Vector3f ga = G.col(0) + bh.cross(G.col(2)) - ab0 * gbt - b0 * ah.dot(gbt);
            Eigen::Map<Eigen::Vector3f>(out) += (ga - ah * ah.dot(ga)) / norm_a_[size_t(a)];
            Eigen::Map<Eigen::Vector3f>(out + 3) += gbt - ah * ah.dot(gbt);
        } else {
            Eigen::Map<Eigen::Vector3f>(out) += so3_left_jacobian(axis_angle_[size_t(a)]).transpose() * tau;
        }
    }
}

}  // namespace intentbody
