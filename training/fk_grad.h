// Forward kinematics of a pose vector (pose_codec.h layout) with the Hips at the origin, and its
// exact gradient: the engine of the trainer's optional FK-position loss.
//
// Positions are root-relative: the Hips sit at the origin, and the Hips rotation of the vector
// (relative to the body heading) turns the whole body, so the positions are in the body heading
// frame. The root translation is the root network's job and is not part of this.
//
// Gradient (reverse mode): with g_k = dL/dp_k, perturbing joint a's local rotation Q_a by
// exp([w]) Q_a (w in the parent's frame) moves every descendant k by (R_parent w) x (p_k - p_a), so
//     dL/dw = tau_a = R_parent^T * sum_{k in subtree(a)} (p_k - p_a) x g_k,
// accumulated in one reverse pass over the joints. Per representation:
//   axis-angle v:  exp(v + d) = exp(J_l(v) d) exp(v), so dL/dv = J_l(v)^T tau, with the left
//                  Jacobian J_l(v) = I + (1 - cos t)/t^2 [v]x + (t - sin t)/t^3 [v]x^2 (t = |v|),
//                  its coefficients evaluated by series near t = 0;
//   6-D (c0, c1):  a matrix gradient G = 1/2 [tau]x Q (the tangent part is all that matters on
//                  SO(3)) taken back through the Gram-Schmidt of quat_from_sixd.
// Degenerate or non-finite entries decode to identity (as decode_pose) and get a zero gradient.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "estimator/model.h"
#include "estimator/skeleton.h"

namespace intentbody {

// Left Jacobian of the SO(3) exponential map at v (exact, stable near and at 0).
Eigen::Matrix3f so3_left_jacobian(const Eigen::Vector3f& v);

class PoseFk {
public:
    // Buffers sized here; forward/backward never allocate.
    PoseFk(const Skeleton& skeleton, RotationRep rep);

    int joints() const { return int(parents_.size()); }
    int pose_dims() const { return dims_; }

    // Decodes `pose` (pose_dims() raw floats) and writes joints() positions (x, y, z each) to
    // `positions`. Keeps what backward() needs (of this call only).
    void forward(const float* pose, float* positions);
    // After forward(): `dl_dpositions` (3 * joints()) -> dL/dpose added into `dl_dpose`.
    void backward(const float* dl_dpositions, float* dl_dpose);

private:
    RotationRep rep_;
    int dims_;
    std::vector<int> parents_;
    std::vector<Eigen::Vector3f> offsets_;
    // Per joint, from the last forward(): local and world rotations, position, whether the local
    // rotation came from a valid entry (else identity, zero gradient), and 6-D intermediates.
    std::vector<Eigen::Matrix3f> local_, world_;
    std::vector<Eigen::Vector3f> pos_, sum_g_, sum_m_;
    std::vector<uint8_t> valid_;
    std::vector<Eigen::Vector3f> axis_angle_;     // axis-angle: the input vector
    std::vector<float> norm_a_, norm_b_, dot_ab_;  // 6-D: |c0|, |c1 - a (a.c1)|, a.c1 (a = c0/|c0|)
    int pose_stride() const { return rep_ == RotationRep::kSixD ? 6 : 3; }
};

}  // namespace intentbody
