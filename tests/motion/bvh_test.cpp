#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "motion/bvh.h"

using namespace intentbody;

namespace {

const char* kGood =
    "HIERARCHY\n"
    "ROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT arm\n  {\n    OFFSET 10 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 5 0 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
    "0 100 0 0 0 90 0 0 0\n"
    "1 100 0 0 0 0 0 0 0\n";

// Expects parse_bvh to throw with a message containing `line` and `why`.
void expect_error(const std::string& text, const std::string& line, const std::string& why) {
    try {
        parse_bvh(text, "t.bvh");
        FAIL() << "no error, expected " << why;
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(line.empty() ? std::string("t.bvh:") : "t.bvh:" + line + ":"), std::string::npos) << m;
        EXPECT_NE(m.find(why), std::string::npos) << m;
    }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const size_t p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
}

}  // namespace

TEST(Bvh, ParsesHierarchyChannelsAndFrames) {
    const Bvh b = parse_bvh(kGood);
    ASSERT_EQ(b.joints.size(), 2u);
    EXPECT_EQ(b.joints[1].parent, 0);
    EXPECT_EQ(b.num_channels, 9);
    EXPECT_EQ(b.joints[1].first_channel, 6);
    EXPECT_EQ(b.num_frames(), 2);
    EXPECT_NEAR(b.fps(), 30.0, 1e-3);
    EXPECT_TRUE(b.joints[1].has_end_site);
    EXPECT_DOUBLE_EQ(b.frame(1)[0], 1.0);
}

TEST(Bvh, ForwardKinematicsAppliesChannelOrder) {
    const Bvh b = parse_bvh(kGood);
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Quaterniond> q;
    bvh_forward_kinematics(b, 0, p, q);
    // Root turned 90 degrees about Y (third rotation channel): the arm's +X offset goes to -Z.
    EXPECT_NEAR(p[1].x(), 0.0, 1e-9);
    EXPECT_NEAR(p[1].y(), 100.0, 1e-9);
    EXPECT_NEAR(p[1].z(), -10.0, 1e-9);
    bvh_forward_kinematics(b, 1, p, q);
    EXPECT_NEAR(p[1].x(), 11.0, 1e-9);
}

TEST(Bvh, WriteThenParseRoundTrips) {
    const Bvh a = parse_bvh(kGood);
    const Bvh b = parse_bvh(format_bvh(a));
    ASSERT_EQ(b.values.size(), a.values.size());
    for (size_t i = 0; i < a.values.size(); ++i) EXPECT_NEAR(a.values[i], b.values[i], 1e-6);
    EXPECT_EQ(b.joints[1].name, "arm");
    EXPECT_NEAR(b.frame_time, a.frame_time, 1e-9);
}

TEST(Bvh, AcceptsCrlfHierarchy) {
    std::string crlf;
    const std::string good = kGood;
    const size_t motion = good.find("MOTION");
    for (size_t i = 0; i < good.size(); ++i) {
        if (good[i] == '\n' && i < motion) crlf += '\r';
        crlf += good[i];
    }
    EXPECT_EQ(parse_bvh(crlf).num_frames(), 2);
}

TEST(BvhErrors, MissingHierarchy) { expect_error(replace(kGood, "HIERARCHY", "HIERARCH"), "1", "missing HIERARCHY"); }
TEST(BvhErrors, MissingMotion) { expect_error(replace(kGood, "MOTION", "MOTIONS"), "", "MOTION"); }
TEST(BvhErrors, BadChannelCount) { expect_error(replace(kGood, "CHANNELS 3", "CHANNELS 4"), "9", "expected 0, 3 or 6"); }
TEST(BvhErrors, ChannelCountDisagreesWithNames) {
    expect_error(replace(kGood, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Xrotation"), "9",
                 "found 2");
}
TEST(BvhErrors, UnknownChannelName) { expect_error(replace(kGood, "Xrotation Yrotation\n    End", "Xrotation Wrotation\n    End"), "9", "unknown channel name 'Wrotation'"); }
TEST(BvhErrors, TooFewValuesOnAFrameLine) { expect_error(replace(kGood, "1 100 0 0 0 0 0 0 0", "1 100 0 0 0 0 0 0"), "20", "has 8 values, expected 9"); }
TEST(BvhErrors, TooManyValuesOnAFrameLine) { expect_error(replace(kGood, "1 100 0 0 0 0 0 0 0", "1 100 0 0 0 0 0 0 0 0"), "20", "more than 9 values"); }
TEST(BvhErrors, NonFiniteValue) { expect_error(replace(kGood, "0 100 0 0 0 90", "0 100 0 0 0 nan"), "19", "not finite"); }
TEST(BvhErrors, NotANumber) { expect_error(replace(kGood, "0 100 0 0 0 90", "0 100 0 0 0 9x"), "19", "not a number"); }
TEST(BvhErrors, NonFiniteOffset) { expect_error(replace(kGood, "OFFSET 10 0 0", "OFFSET 10 inf 0"), "8", "not a finite number"); }
TEST(BvhErrors, FrameCountMismatch) { expect_error(replace(kGood, "Frames: 2", "Frames: 3"), "", "has 2 frame lines"); }
TEST(BvhErrors, BadFrameTime) { expect_error(replace(kGood, "Frame Time: 0.0333333", "Frame Time: 0"), "18", "Frame Time"); }
TEST(BvhErrors, MissingFramesLine) { expect_error(replace(kGood, "Frames: 2", "Framez 2"), "17", "Frames: N"); }
TEST(BvhErrors, UnbalancedBraces) { expect_error(replace(kGood, "    }\n  }\n}\n", "    }\n  }\n"), "", "unexpected end of the hierarchy"); }
TEST(BvhErrors, MissingFileNamesThePath) {
    try {
        read_bvh("/nonexistent/x.bvh");
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/x.bvh"), std::string::npos);
    }
}

// A lying 'Frames:' must not size the allocation (it threw std::bad_alloc / length_error).
TEST(BvhErrors, EnormousFramesCountIsAMismatchNotAnAllocation) {
    for (const char* n : {"Frames: 2000000000", "Frames: 999999999999", "Frames: 9223372036854775807"})
        expect_error(replace(kGood, "Frames: 2", n), "", "but the file has 2 frame lines");
}

// Deep nesting recursed once per level until the stack ran out (a segfault at ~10^5 levels).
TEST(BvhErrors, DeepNestingIsRefusedNotAStackOverflow) {
    std::string t = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    const int depth = 100000;
    for (int i = 0; i < depth; ++i) t += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    for (int i = 0; i <= depth; ++i) t += "}\n";
    t += "MOTION\nFrames: 0\nFrame Time: 0.1\n";
    expect_error(t, "", "levels");
}

// Frame times far outside real capture rates made resampling allocate or loop without end.
TEST(BvhErrors, FrameTimeOutsideRealRatesIsRefused) {
    for (const char* ft : {"Frame Time: 1e300", "Frame Time: 100000", "Frame Time: 1e-300"})
        expect_error(replace(kGood, "Frame Time: 0.0333333", ft), "18", "expected 'Frame Time: T' with T from 0.0001 to 10 seconds");
    EXPECT_NO_THROW(parse_bvh(replace(kGood, "Frame Time: 0.0333333", "Frame Time: .0083333"), "t.bvh"));
}
