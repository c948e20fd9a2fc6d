#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "motion/motion_library.h"
#include "motion/retarget.h"
#include "estimator/rotation.h"

using namespace intentbody;
namespace fs = std::filesystem;

namespace {

// An avatar clip exported as BVH with renamed joints ("src_<name>"), i.e. "another rig".
Bvh renamed_rig(const MotionClip& clip, double unit_scale) {
    Bvh b = avatar_bvh_from_clip(clip);
    for (auto& j : b.joints) {
        j.name = "src_" + j.name;
        j.offset *= unit_scale;
    }
    for (int f = 0; f < b.num_frames(); ++f)
        for (int c = 0; c < 3; ++c) b.values[size_t(f) * b.num_channels + c] *= unit_scale;
    return b;
}

std::string map_json() {
    std::string s = "{";
    for (int j : kRequiredMappedJoints) s += "\"" + default_skeleton().names[j] + "\": \"src_" + default_skeleton().names[j] + "\",";
    s += "\"Spine2\": \"src_Spine2\"}";
    return s;
}

void expect_map_error(const std::string& json, const std::string& why) {
    try {
        parse_joint_map(json, "map.json");
        FAIL() << "no error, expected " << why;
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("map.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(Retarget, AvatarBvhRoundTrip) {
    const MotionClip c = generate_motion(MotionClass::kDeepLungeRight, {});
    const MotionClip r = clip_from_avatar_bvh(parse_bvh(format_bvh(avatar_bvh_from_clip(c))));
    ASSERT_EQ(r.num_frames(), c.num_frames());
    std::vector<Eigen::Vector3f> a(25), b(25);
    std::vector<Eigen::Quaternionf> qa(25), qb(25);
    for (int f = 0; f < c.num_frames(); ++f) {
        clip_pose(c, f, a.data(), qa.data());
        clip_pose(r, f, b.data(), qb.data());
        for (int j = 0; j < 25; ++j) ASSERT_LT((a[j] - b[j]).norm(), 1e-4f) << f << " " << j;
    }
}

TEST(Retarget, CustomJointMapReproducesTheSourceWithinAMillimetre) {
    MotionClip c = generate_motion(MotionClass::kSquat, {});
    c = heading_rotated(c, 0.7f);  // not facing -Z: retargeting puts the start back at -Z
    JointMap map = parse_joint_map(map_json(), "map.json");
    map.unit_to_m = 0.0254;  // the "other rig" is in inches
    const Bvh src = renamed_rig(c, 1.0 / 2.54);
    RetargetStats st;
    RetargetOptions opt;
    const MotionClip r = retarget(src, map, opt, &st);
    ASSERT_EQ(r.num_frames(), c.num_frames());
    for (int e = 0; e < 5; ++e) {
        EXPECT_LT(st.max_error[e], 0.01) << "effector " << e;
        EXPECT_LT(st.max_global[e], 0.01) << "same proportions: global also within 1 cm, effector " << e;
    }
    EXPECT_NEAR(heading_of(r.frame_rotations(0)[0]), 0.f, 1e-3f);
    EXPECT_NEAR(r.root[0].x(), 0.f, 1e-5f);
    EXPECT_NEAR(r.root[0].y(), c.root[0].y(), 1e-3f);
    // keep_source_size: inches -> metres gives back the avatar's own size.
    opt.keep_source_size = true;
    const MotionClip k = retarget(src, map, opt, nullptr);
    EXPECT_NEAR(k.skeleton.height(), default_skeleton().height(), 1e-3f);
}

// A source whose floor is not at y = 0 (its feet above or below it, as the rigs of shared/data/mocap
// have them) still gives a clip standing on the floor; feet_on_floor = false keeps the source's height.
TEST(Retarget, PutsTheFeetOnTheFloorWhereverTheSourcesFloorIs) {
    const MotionClip c = generate_motion(MotionClass::kSquat, {});
    EXPECT_NEAR(floor_lift(c), 0.f, 1e-4f) << "the built-in motions stand on the floor";
    const JointMap map = parse_joint_map(map_json(), "map.json");
    for (double floor_y : {0.2, -0.15}) {
        Bvh src = renamed_rig(c, 1.0);  // centimetres, the map's default unit
        for (int f = 0; f < src.num_frames(); ++f) src.values[size_t(f) * src.num_channels + 1] += floor_y * 100.0;
        const MotionClip r = retarget(src, map);
        ASSERT_EQ(r.num_frames(), c.num_frames());
        for (int f = 0; f < r.num_frames(); f += 10)
            EXPECT_NEAR(r.root[size_t(f)].y(), c.root[size_t(f)].y(), 1e-3f) << "floor " << floor_y << ", frame " << f;
        RetargetOptions keep;
        keep.feet_on_floor = false;
        EXPECT_NEAR(retarget(src, map, keep).root[0].y(), c.root[0].y() + floor_y, 1e-3f) << "floor " << floor_y;
    }
}

TEST(Retarget, DetectsNoBuiltInRigForAnUnknownSkeleton) {
    const Bvh b = renamed_rig(generate_motion(MotionClass::kSquat, {}), 1.0);
    EXPECT_EQ(detect_joint_map(b), nullptr);
    EXPECT_FALSE(is_avatar_bvh(b));
    EXPECT_TRUE(is_avatar_bvh(avatar_bvh_from_clip(generate_motion(MotionClass::kSquat, {}))));
}

TEST(JointMapErrors, UnknownAvatarJoint) { expect_map_error("{\"Hipz\": \"hip\"}", "unknown avatar joint 'Hipz'"); }
TEST(JointMapErrors, NotAnObject) { expect_map_error("[1, 2]", "expected an object"); }
TEST(JointMapErrors, NonStringValue) { expect_map_error("{\"Hips\": 3}", "\"Hips\" must be a non-empty string"); }
TEST(JointMapErrors, MissingRequiredJoint) { expect_map_error("{\"Hips\": \"hip\"}", "'Head' is required"); }
TEST(JointMapErrors, InvalidJson) { expect_map_error("{\"Hips\": ", "not valid JSON"); }
TEST(JointMapErrors, UnknownSourceJoint) {
    JointMap map = parse_joint_map(map_json(), "map.json");
    map.source[kLeftHand] = "src_LeftPaw";
    const Bvh b = renamed_rig(generate_motion(MotionClass::kSquat, {}), 1.0);
    try {
        check_joint_map(map, b, "x.bvh");
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("'LeftHand' maps to 'src_LeftPaw', which is not a joint of x.bvh"),
                  std::string::npos)
            << e.what();
    }
}

// One (short) file of each rig in shared/data/mocap: end effectors within 1 cm of the source
// scaled chain by chain to the avatar, the T-pose frame dropped where the rig adds one, and the
// facing converted (walks and forward jumps go towards -Z).
TEST(RetargetSharedData, EveryRigWithinOneCentimetre) {
    const fs::path dir = fs::path(INTENTBODY_SHARED_DIR) / "data" / "mocap";
    if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent: shared mocap data not available";
    struct Case {
        const char* file;
        const char* rig;
        bool moves_forward;
    } cases[] = {{"cmu/02/02_01.bvh", "cgspeed_daz", true},
                 {"cmu_cc3/006/006_09.bvh", "cc3", false},
                 {"cmu_mb/13/CMU_13_29.bvh", "cgspeed_mb", false},
                 {"cmu_amc2bvh/16/16_05.bvh", "asf", true},
                 {"hdm05_amc2bvh/bd/HDM_bd_squat1Reps_001_120.bvh", "asf", false}};
    for (const Case& c : cases) {
        const fs::path p = dir / c.file;
        if (!fs::exists(p)) GTEST_SKIP() << p << " is absent";
        Bvh bvh = read_bvh(p.string());
        const JointMap* map = detect_joint_map(bvh);
        ASSERT_NE(map, nullptr) << c.file;
        EXPECT_EQ(map->name, c.rig) << c.file;
        const int frames = bvh.num_frames();
        bvh = bvh_frames(bvh, 0, std::min(frames, 700));  // keeps frame 0 (the T-pose) for calibration
        RetargetStats st;
        const MotionClip clip = retarget(bvh, *map, {}, &st);
        EXPECT_EQ(clip.num_frames(), bvh.num_frames() - map->drop_first_frames) << c.file;
        for (int e = 0; e < 5; ++e) EXPECT_LT(st.max_error[e], 0.01) << c.file << " effector " << e;
        EXPECT_NO_THROW(clip.validate());
        std::vector<Eigen::Vector3f> pos(25);
        std::vector<Eigen::Quaternionf> q(25);
        clip_pose(clip, 0, pos.data(), q.data());
        EXPECT_GT(pos[kHead].y(), 1.2f) << c.file << ": standing at the start";
        EXPECT_LT(std::min(pos[kLeftFoot].y(), pos[kRightFoot].y()), 0.25f) << c.file;
        EXPECT_NEAR(floor_lift(clip), 0.f, 1e-4f) << c.file << ": the feet on the floor";
        RetargetOptions source_floor;
        source_floor.feet_on_floor = false;
        std::printf("%-50s source floor %+.3f m\n", c.file, -floor_lift(retarget(bvh, *map, source_floor)));
        if (c.moves_forward) {
            EXPECT_LT(clip.root.back().z(), -0.3f) << c.file << ": moves towards -Z";
        }
    }
}
