#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "estimator/features.h"
#include "estimator/rotation.h"

using namespace intentbody;

namespace {

// Head and hands on constant-acceleration paths: p(t) = p0 + v0 t + a t^2 / 2.
struct Path {
    Eigen::Vector3d p0, v0, a;
    Eigen::Vector3d pos(double t) const { return p0 + v0 * t + 0.5 * a * t * t; }
    Eigen::Vector3d vel(double t) const { return v0 + a * t; }
};
const Path kPaths[3] = {
    {{0.1, 1.2, -0.2}, {0.3, -0.1, 0.2}, {-0.5, 0.4, 1.0}},
    {{-0.3, 0.9, -0.4}, {0.0, 0.6, -0.2}, {2.0, -1.0, 0.5}},
    {{0.35, 1.0, -0.3}, {-0.4, 0.0, 0.1}, {0.3, 1.5, -2.0}},
};

TrackingSample sample_at(double t, const Eigen::Quaternionf& head_q, const Eigen::Quaternionf& world = Eigen::Quaternionf::Identity(),
                         const Eigen::Vector3f& shift = Eigen::Vector3f::Zero()) {
    TrackingSample s;
    s.t = t;
    Pose* p[3] = {&s.head, &s.left, &s.right};
    for (int k = 0; k < 3; ++k) {
        p[k]->position = world * kPaths[k].pos(t).cast<float>() + shift;
        p[k]->orientation = world * head_q;
    }
    s.flags = kAllValid;
    return s;
}

}  // namespace

TEST(Features, ConstantAccelerationGivesExactDerivativesRoomFrame) {
    ModelMetadata meta;
    meta.feature_frame = FeatureFrame::kRoom;
    FeatureBuilder fb(meta);
    ASSERT_EQ(fb.dims(), kPaperFeatureDims);
    const Eigen::Quaternionf q(Eigen::AngleAxisf(0.4f, Eigen::Vector3f(0.2f, 1.f, 0.1f).normalized()));
    float f[30];
    for (int k = 0; k < 10; ++k) {
        const double t = k / 30.0;
        fb.push(sample_at(t, q), f);
        if (k < 2) continue;  // the difference stencils need three frames
        EXPECT_LT((Eigen::Map<Eigen::Vector3f>(f) - axis_angle_from_quat(q)).norm(), 1e-6);
        for (int p = 0; p < 3; ++p)
            for (int a = 0; a < 3; ++a) {
                EXPECT_NEAR(f[3 + 3 * p + a], kPaths[p].pos(t)[a], 1e-6) << "position " << p << a;
                EXPECT_NEAR(f[12 + 3 * p + a], kPaths[p].vel(t)[a], 1e-4) << "velocity " << p << a;
                EXPECT_NEAR(f[21 + 3 * p + a], kPaths[p].a[a], 2e-3) << "acceleration " << p << a;
            }
    }
}

TEST(Features, ConstantAccelerationGivesExactDerivativesBodyFrame) {
    ModelMetadata meta;  // body frame by default
    FeatureBuilder fb(meta);
    const float yaw = 0.8f;
    const Eigen::Quaternionf q = yaw_quat(yaw);
    const Eigen::Quaternionf to_body = yaw_quat(-yaw);
    float f[30];
    for (int k = 0; k < 10; ++k) {
        const double t = k / 30.0;
        fb.push(sample_at(t, q), f);
        EXPECT_NEAR(fb.seat_frame().yaw, yaw, 1e-6);  // the head never turns: the seat keeps its heading
        if (k < 2) continue;
        for (int p = 0; p < 3; ++p) {
            const Eigen::Vector3f v = to_body * kPaths[p].vel(t).cast<float>();
            const Eigen::Vector3f a = to_body * kPaths[p].a.cast<float>();
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(f[12 + 3 * p + c], v[c], 1e-4);
                EXPECT_NEAR(f[21 + 3 * p + c], a[c], 2e-3);
            }
        }
    }
}

TEST(Features, BodyFrameIgnoresWhereTheSeatIs) {
    // The same motion performed in another place of the room, facing elsewhere, gives the same features.
    ModelMetadata meta;
    FeatureBuilder a(meta), b(meta);
    const Eigen::Quaternionf world = yaw_quat(2.1f);
    const Eigen::Vector3f shift(3.f, 0.f, -2.f);
    const Eigen::Quaternionf q = yaw_quat(0.3f) * Eigen::Quaternionf(Eigen::AngleAxisf(-0.3f, Eigen::Vector3f::UnitX()));
    float fa[30], fb[30];
    for (int k = 0; k < 40; ++k) {
        a.push(sample_at(k / 30.0, q), fa);
        b.push(sample_at(k / 30.0, q, world, shift), fb);
        for (int i = 0; i < 30; ++i) EXPECT_NEAR(fa[i], fb[i], 2e-3) << "frame " << k << " feature " << i;
    }
}

TEST(Features, SeatFollowsSlowlyNotInstantly) {
    ModelMetadata meta;
    FeatureBuilder fb(meta);
    float f[30];
    TrackingSample s = sample_at(0, Eigen::Quaternionf::Identity());
    fb.push(s, f);
    // The head turns 90 degrees and stays: after one frame the seat has barely moved, after
    // 5 time constants it has followed.
    s.head.orientation = yaw_quat(1.5f);
    fb.push(s, f);
    EXPECT_LT(fb.seat_frame().yaw, 0.05f);
    EXPECT_GT(f[1], 1.4f);  // the head rotation feature shows the turn (about +Y)
    for (int k = 0; k < int(5 * kSeatTimeConstantS * 30); ++k) fb.push(s, f);
    EXPECT_NEAR(fb.seat_frame().yaw, 1.5f, 0.02f);
}

TEST(Features, HeadFrameFollowsTheHeadAtOnce) {
    // A user walking and turning: in the "head" frame the head stays at the origin (its height
    // only), the hands keep their offsets from it, and the yaw is the head's heading every frame.
    ModelMetadata meta;
    meta.feature_frame = FeatureFrame::kHead;
    FeatureBuilder head(meta);
    ModelMetadata body_meta;
    FeatureBuilder body(body_meta);
    float f[30], fbody[30];
    for (int k = 0; k < 90; ++k) {
        const float yaw = 0.02f * float(k);
        const Eigen::Vector3f at(1.2f * float(k) / 30.f, 0.f, -0.5f * float(k) / 30.f);  // walking
        TrackingSample s;
        s.t = k / 30.0;
        s.flags = kAllValid;
        s.head = {at + Eigen::Vector3f(0, 1.6f, 0), yaw_quat(yaw)};
        s.left = {at + yaw_quat(yaw) * Eigen::Vector3f(-0.25f, 1.0f, -0.1f), yaw_quat(yaw)};
        s.right = {at + yaw_quat(yaw) * Eigen::Vector3f(0.25f, 1.0f, -0.1f), yaw_quat(yaw)};
        head.push(s, f);
        body.push(s, fbody);
        EXPECT_NEAR(head.seat_frame().yaw, yaw, 1e-5f) << k;
        EXPECT_NEAR(f[3], 0.f, 1e-4f) << k;   // head x
        EXPECT_NEAR(f[4], 1.6f, 1e-4f) << k;  // head height
        EXPECT_NEAR(f[5], 0.f, 1e-4f) << k;   // head z
        EXPECT_NEAR(f[6], -0.25f, 1e-4f) << k;  // left hand x, relative to the head
        EXPECT_NEAR(f[8], -0.1f, 1e-4f) << k;   // left hand z
        EXPECT_NEAR(f[1], 0.f, 1e-4f) << k;     // no head rotation relative to the frame
    }
    EXPECT_GT(std::hypot(fbody[3], fbody[5]), 1.0f);  // the seat-following frame lags the walker by metres
}

TEST(Features, SeatFeaturesShowTheOffsetFromTheSeatFollowingFrame) {
    // "+seat": the head's floor point relative to the body frame (which follows over 4 s) and that
    // frame's heading, in the feature frame. In the body frame itself they repeat its own head
    // x, z and a zero angle; in the head frame they show a lean the frame itself follows at once.
    for (FeatureFrame frame : {FeatureFrame::kBodyRelative, FeatureFrame::kHead}) {
        ModelMetadata meta;
        meta.feature_set = "paper30+ori+seat";
        meta.feature_frame = frame;
        FeatureBuilder fb(meta);
        ASSERT_EQ(fb.dims(), 46);
        float f[46];
        TrackingSample s = sample_at(0, Eigen::Quaternionf::Identity());
        s.head = {Eigen::Vector3f(0.f, 1.6f, 0.f), yaw_quat(0.4f)};
        for (int k = 0; k < 30; ++k) fb.push(s, f);  // settled
        EXPECT_NEAR(f[42], 0.f, 1e-4f);
        EXPECT_NEAR(f[43], 0.f, 1e-4f);
        s.head.position += yaw_quat(0.4f) * Eigen::Vector3f(0.25f, 0.f, 0.f);  // a lean to the right, then held
        for (int k = 0; k < 3; ++k) fb.push(s, f);
        EXPECT_NEAR(f[42], 0.25f, 0.02f) << int(frame);  // still almost all of it: the seat follows slowly
        EXPECT_NEAR(f[43], 0.f, 1e-3f);
        EXPECT_NEAR(f[44], 0.f, 1e-4f);  // same heading
        EXPECT_NEAR(f[45], 1.f, 1e-4f);
        if (frame == FeatureFrame::kHead) {
            EXPECT_NEAR(f[3], 0.f, 1e-4f);  // the head frame's own x hides it
        }
        else EXPECT_NEAR(f[3], f[42], 1e-5f);
        s.head.orientation = yaw_quat(0.9f);  // turning the head shows in the angle in the head frame only
        fb.push(s, f);
        EXPECT_NEAR(std::asin(f[44]), frame == FeatureFrame::kHead ? -0.5f : 0.f, 0.02f) << int(frame);
        EXPECT_NEAR(f[44] * f[44] + f[45] * f[45], 1.f, 1e-4f) << int(frame);  // sin and cos of one angle
        EXPECT_NEAR(f[45], frame == FeatureFrame::kHead ? std::cos(0.5f) : 1.f, 0.02f) << int(frame);
    }
}

TEST(Features, NonFiniteFirstHeadDoesNotPoisonTheFrame) {
    // A non-finite head at the first sample after reset() (FeatureBuilder used directly; the
    // estimator's resampler never passes one): the frames start at the room origin and then
    // follow the head, the features stay finite.
    for (FeatureFrame frame : {FeatureFrame::kBodyRelative, FeatureFrame::kHead}) {
        ModelMetadata meta;
        meta.feature_frame = frame;
        FeatureBuilder fb(meta);
        float f[30];
        TrackingSample s = sample_at(0, Eigen::Quaternionf::Identity());
        s.head.position.x() = std::numeric_limits<float>::quiet_NaN();
        fb.push(s, f);
        EXPECT_TRUE(fb.seat_frame().origin.allFinite()) << int(frame);
        s.head.position = Eigen::Vector3f(1.f, 1.6f, 0.f);
        for (int k = 0; k < 30 * 20; ++k) fb.push(s, f);
        EXPECT_NEAR(fb.seat_frame().origin.x(), 1.f, 0.01f) << int(frame);  // 5 time constants
        for (float v : f) EXPECT_TRUE(std::isfinite(v));
    }
}

TEST(Features, OrientationSetAndNonFinite) {
    ModelMetadata meta;
    meta.feature_set = "paper30+ori";
    FeatureBuilder fb(meta);
    EXPECT_EQ(fb.dims(), 42);
    float f[42];
    TrackingSample s = sample_at(0, Eigen::Quaternionf::Identity());
    s.left.position.x() = NAN;
    s.left.orientation = grip_from_wrist(Eigen::Quaternionf::Identity(), true);
    fb.push(s, f);
    for (float v : f) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NEAR(f[30], 1.f, 1e-6);  // the grip of a wrist in the T-pose: first column (1, 0, 0)
    meta.feature_set = "paper99";
    EXPECT_THROW(FeatureBuilder{meta}, std::invalid_argument);
}

// "+ori": the orientation of the wrist each controller's grip pose stands for
// (skeleton.h wrist_from_grip), as a 6-D rotation in the feature frame (the seat's heading taken
// out), left at 30..35 and right at 36..41. Two different hand orientations, and a seat turned
// away from the room's axes, so that neither a missing frame change, nor one hand written twice,
// nor a grip taken for a wrist goes unseen.
TEST(Features, HandOrientationsAreEachInTheFeatureFrame) {
    ModelMetadata meta;
    meta.feature_set = "paper30+ori";
    FeatureBuilder fb(meta);
    ASSERT_EQ(fb.dims(), 42);
    const float yaw = 1.1f;
    const Eigen::Quaternionf left = yaw_quat(yaw) * Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitX()));
    const Eigen::Quaternionf right = yaw_quat(yaw) * Eigen::Quaternionf(Eigen::AngleAxisf(-0.9f, Eigen::Vector3f(0.f, 0.6f, 0.8f)));
    float f[42];
    for (int k = 0; k < 5; ++k) {
        TrackingSample s = sample_at(k / 30.0, yaw_quat(yaw));
        s.left.orientation = grip_from_wrist(left, true);
        s.right.orientation = grip_from_wrist(right, false);
        fb.push(s, f);
        ASSERT_NEAR(fb.seat_frame().yaw, yaw, 1e-5f);
        const Eigen::Matrix<float, 6, 1> l = sixd_from_quat(Eigen::Quaternionf(yaw_quat(-yaw) * left));
        const Eigen::Matrix<float, 6, 1> r = sixd_from_quat(Eigen::Quaternionf(yaw_quat(-yaw) * right));
        for (int i = 0; i < 6; ++i) {
            EXPECT_NEAR(f[30 + i], l[i], 1e-5f) << "left " << i;
            EXPECT_NEAR(f[36 + i], r[i], 1e-5f) << "right " << i;
        }
    }
}

// The seat's heading follows the head's by how level the head looks: looking (almost) straight
// down, the head's heading says little and the seat must not swing round with it.
TEST(Features, SeatIgnoresTheHeadingOfAHeadLookingStraightDown) {
    ModelMetadata meta;
    FeatureBuilder fb(meta);
    float f[30];
    TrackingSample s = sample_at(0, Eigen::Quaternionf::Identity());
    fb.push(s, f);
    const float pitch = -1.5620f;  // 89.5 degrees down: forward axis 0.0087 off vertical
    s.head.orientation = yaw_quat(1.5f) * Eigen::Quaternionf(Eigen::AngleAxisf(pitch, Eigen::Vector3f::UnitX()));
    for (int k = 0; k < int(5 * kSeatTimeConstantS * 30); ++k) fb.push(s, f);
    EXPECT_LT(std::abs(fb.seat_frame().yaw), 0.2f);  // a level head would have taken it to 1.5
}

TEST(Features, ForRecordingResamplesToModelRate) {
    std::vector<TrackingSample> in;
    for (int k = 0; k <= 180; ++k) in.push_back(sample_at(k / 90.0, Eigen::Quaternionf::Identity()));
    ModelMetadata meta;
    std::vector<double> times;
    std::vector<SeatFrame> frames;
    const std::vector<float> f = features_for_recording(meta, in, &times, &frames);
    ASSERT_EQ(times.size(), 61u);  // 2 s at 30 Hz, both ends included
    EXPECT_EQ(f.size(), 61u * 30u);
    EXPECT_EQ(frames.size(), 61u);
    EXPECT_NEAR(times.back(), 2.0, 1e-9);
}

// input_scale "user_height": a person k times the skeleton's size, everything they do k times as
// large (about the room's origin), sees the features of the skeleton's size; the seat frame stays
// in the room's metres. A model without the key ignores the scale.
TEST(Features, AUserHeightModelSeesEveryPersonAtTheSkeletonsSize) {
    for (const char* set : {"paper30", "paper30+ori+seat"}) {
        SCOPED_TRACE(set);
        ModelMetadata meta;
        meta.feature_set = set;
        meta.input_scale = InputScale::kUserHeight;
        ModelMetadata metres = meta;
        metres.input_scale = InputScale::kNone;
        const float k = 1.15f;
        const Eigen::Quaternionf q(Eigen::AngleAxisf(0.3f, Eigen::Vector3f(0.1f, 1.f, 0.2f).normalized()));
        FeatureBuilder unit(meta), big(meta, k), big_metres(metres, k);
        std::vector<float> a(size_t(unit.dims())), b(a.size()), c(a.size());
        for (int f = 0; f < 40; ++f) {
            const TrackingSample s = sample_at(f / 30.0, q);
            TrackingSample sk = s;
            for (Pose* p : {&sk.head, &sk.left, &sk.right}) p->position *= k;
            unit.push(s, a.data());
            big.push(sk, b.data());
            big_metres.push(sk, c.data());
            for (size_t i = 0; i < a.size(); ++i)
                ASSERT_NEAR(b[i], a[i], 2e-4f * (1.f + std::abs(a[i]))) << "frame " << f << " feature " << i;
            EXPECT_NEAR(big.seat_frame().origin.x(), k * unit.seat_frame().origin.x(), 1e-5f);
        }
        // Without the key the person's features are their metres: the head's height is k times.
        EXPECT_NEAR(c[4], k * a[4], 1e-4f);
        EXPECT_GT(std::abs(c[4] - a[4]), 0.05f);
    }
}
