#include "motion/motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimator/rotation.h"

namespace intentbody {

void MotionClip::resize(int frames) {
    rotations.resize(size_t(frames) * num_joints(), Eigen::Quaternionf::Identity());
    root.resize(frames, Eigen::Vector3f::Zero());
}

void MotionClip::validate() const {
    if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("motion clip: fps " + std::to_string(fps) + ", expected > 0");
    skeleton.validate();
    if (rotations.size() != root.size() * size_t(num_joints()))
        throw std::invalid_argument("motion clip: " + std::to_string(rotations.size()) + " rotations for " +
                                    std::to_string(root.size()) + " frames of " + std::to_string(num_joints()) +
                                    " joints");
    for (size_t i = 0; i < rotations.size(); ++i)
        if (!rotations[i].coeffs().allFinite() || std::abs(rotations[i].norm() - 1.f) > 1e-3f)
            throw std::invalid_argument("motion clip: frame " + std::to_string(i / num_joints()) + " joint " +
                                        skeleton.names[i % num_joints()] + " has a non-unit or non-finite rotation");
    for (size_t f = 0; f < root.size(); ++f)
        if (!root[f].allFinite())
            throw std::invalid_argument("motion clip: frame " + std::to_string(f) + " has a non-finite root position");
}

void clip_pose(const MotionClip& clip, int frame, Eigen::Vector3f* out_p, Eigen::Quaternionf* out_q) {
    forward_kinematics(clip.skeleton, clip.frame_rotations(frame), clip.root[frame], out_p, out_q);
}

void sample_clip(const MotionClip& clip, double t, Eigen::Quaternionf* out_local, Eigen::Vector3f* out_root) {
    const int n = clip.num_frames(), J = clip.num_joints();
    if (n == 0) {
        for (int j = 0; j < J; ++j) out_local[j] = Eigen::Quaternionf::Identity();
        *out_root = Eigen::Vector3f::Zero();
        return;
    }
    const double x = std::clamp(t * clip.fps, 0.0, double(n - 1));
    const int i0 = std::min(int(x), n - 1), i1 = std::min(i0 + 1, n - 1);
    const float a = float(x - i0);
    const Eigen::Quaternionf* r0 = clip.frame_rotations(i0);
    const Eigen::Quaternionf* r1 = clip.frame_rotations(i1);
    for (int j = 0; j < J; ++j) out_local[j] = r0[j].slerp(a, r1[j]).normalized();
    *out_root = clip.root[i0] * (1.f - a) + clip.root[i1] * a;
}

MotionClip resampled(const MotionClip& clip, double fps) {
    if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("resampled: fps must be > 0");
    MotionClip out;
    out.fps = fps;
    out.skeleton = clip.skeleton;
    const int frames = clip.num_frames() == 0 ? 0 : int(std::floor(clip.duration() * fps + 1e-6)) + 1;
    out.resize(frames);
    for (int f = 0; f < frames; ++f) sample_clip(clip, f / fps, out.frame_rotations(f), &out.root[f]);
    return out;
}

MotionClip tempo_changed(const MotionClip& clip, double factor) {
    if (!(factor > 0)) throw std::invalid_argument("tempo_changed: factor must be > 0");
    // Resampling at fps * factor and relabelling the result as fps plays it `factor` times faster.
    MotionClip out = resampled(clip, clip.fps / factor);
    out.fps = clip.fps;
    return out;
}

int mirror_joint(int j) {
    if (j >= kLeftShoulder && j <= kLeftHand) return j + (kRightShoulder - kLeftShoulder);
    if (j >= kRightShoulder && j <= kRightHand) return j - (kRightShoulder - kLeftShoulder);
    if (j >= kLeftUpLeg && j <= kLeftToeEnd) return j + (kRightUpLeg - kLeftUpLeg);
    if (j >= kRightUpLeg && j <= kRightToeEnd) return j - (kRightUpLeg - kLeftUpLeg);
    return j;
}

MotionClip mirrored(const MotionClip& clip) {
    if (clip.num_joints() != kNumAvatarJoints) throw std::invalid_argument("mirrored: needs the 25-joint avatar skeleton");
    MotionClip out = clip;
    // Reflection x -> -x conjugates a rotation to (w, x, -y, -z).
    auto reflect = [](const Eigen::Quaternionf& q) { return Eigen::Quaternionf(q.w(), q.x(), -q.y(), -q.z()); };
    for (int j = 0; j < kNumAvatarJoints; ++j) {
        const Eigen::Vector3f& o = clip.skeleton.offsets[mirror_joint(j)];
        out.skeleton.offsets[j] = Eigen::Vector3f(-o.x(), o.y(), o.z());
    }
    for (int f = 0; f < clip.num_frames(); ++f) {
        const Eigen::Quaternionf* in = clip.frame_rotations(f);
        Eigen::Quaternionf* o = out.frame_rotations(f);
        for (int j = 0; j < kNumAvatarJoints; ++j) o[j] = reflect(in[mirror_joint(j)]);
        out.root[f].x() = -clip.root[f].x();
    }
    return out;
}

MotionClip body_scaled(const MotionClip& clip, float factor) {
    if (!(factor > 0)) throw std::invalid_argument("body_scaled: factor must be > 0");
    MotionClip out = clip;
    out.skeleton = clip.skeleton.scaled(factor);
    for (auto& r : out.root) r *= factor;
    return out;
}

MotionClip heading_rotated(const MotionClip& clip, float yaw) {
    MotionClip out = clip;
    if (clip.num_frames() == 0) return out;
    const Eigen::Quaternionf q = yaw_quat(yaw);
    const Eigen::Vector3f pivot(clip.root[0].x(), 0.f, clip.root[0].z());
    for (int f = 0; f < clip.num_frames(); ++f) {
        out.root[f] = pivot + q * (clip.root[f] - pivot);
        out.frame_rotations(f)[0] = (q * clip.frame_rotations(f)[0]).normalized();
    }
    return out;
}

MotionClip sub_clip(const MotionClip& clip, int first, int count) {
    first = std::clamp(first, 0, clip.num_frames());
    count = std::clamp(count, 0, clip.num_frames() - first);
    MotionClip out;
    out.fps = clip.fps;
    out.skeleton = clip.skeleton;
    out.rotations.assign(clip.rotations.begin() + size_t(first) * clip.num_joints(),
                         clip.rotations.begin() + size_t(first + count) * clip.num_joints());
    out.root.assign(clip.root.begin() + first, clip.root.begin() + first + count);
    return out;
}

MotionClip arms_swapped(const MotionClip& body, const MotionClip& arms) {
    if (body.num_joints() != arms.num_joints() || std::abs(body.fps - arms.fps) > 1e-9)
        throw std::invalid_argument("arms_swapped: clips differ in fps or joint count");
    MotionClip out = body;
    if (arms.num_frames() == 0) return out;
    std::vector<int> arm_joints;
    for (const char* side : {"Left", "Right"})
        for (const char* part : {"Shoulder", "Arm", "ForeArm", "Hand"}) {
            const int j = body.skeleton.index_of(std::string(side) + part);
            if (j < 0) throw std::invalid_argument(std::string("arms_swapped: the skeleton has no ") + side + part);
            arm_joints.push_back(j);
        }
    for (int f = 0; f < out.num_frames(); ++f) {
        const Eigen::Quaternionf* src = arms.frame_rotations(f % arms.num_frames());
        Eigen::Quaternionf* dst = out.frame_rotations(f);
        for (int j : arm_joints) dst[j] = src[j];
    }
    return out;
}

MotionClip spliced(const MotionClip& a, const MotionClip& b, double blend_seconds) {
    if (a.num_joints() != b.num_joints() || std::abs(a.fps - b.fps) > 1e-9)
        throw std::invalid_argument("spliced: clips differ in fps or joint count");
    if (a.num_frames() == 0) return b;
    if (b.num_frames() == 0) return a;
    const int J = a.num_joints();
    const int blend = std::clamp(int(std::lround(blend_seconds * a.fps)), 0, std::min(a.num_frames(), b.num_frames()) - 1);
    // Align b: its first blended frame takes the heading and floor position of a's frame there.
    const int ia = a.num_frames() - 1 - blend;
    const float yaw = heading_of(a.frame_rotations(ia)[0]) - heading_of(b.frame_rotations(0)[0]);
    const Eigen::Quaternionf q = yaw_quat(yaw);
    const Eigen::Vector3f pa(a.root[ia].x(), 0.f, a.root[ia].z()), pb(b.root[0].x(), 0.f, b.root[0].z());
    MotionClip bb = b;
    for (int f = 0; f < b.num_frames(); ++f) {
        bb.root[f] = pa + q * (b.root[f] - pb);
        bb.frame_rotations(f)[0] = (q * b.frame_rotations(f)[0]).normalized();
    }
    MotionClip out = sub_clip(a, 0, ia);
    const int total = ia + bb.num_frames();
    out.resize(total);
    for (int f = 0; f < bb.num_frames(); ++f) {
        const int fo = ia + f;
        Eigen::Quaternionf* o = out.frame_rotations(fo);
        const Eigen::Quaternionf* rb = bb.frame_rotations(f);
        if (f <= blend && blend > 0) {
            // Smoothstep weight from a (w = 0) to b (w = 1).
            const float u = float(f) / float(blend), w = u * u * (3.f - 2.f * u);
            const Eigen::Quaternionf* ra = a.frame_rotations(ia + f);
            for (int j = 0; j < J; ++j) o[j] = ra[j].slerp(w, rb[j]).normalized();
            out.root[fo] = a.root[ia + f] * (1.f - w) + bb.root[f] * w;
        } else {
            for (int j = 0; j < J; ++j) o[j] = rb[j];
            out.root[fo] = bb.root[f];
        }
    }
    return out;
}

}  // namespace intentbody
