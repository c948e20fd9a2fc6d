#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/retarget.h"

using namespace intentbody;
namespace fs = std::filesystem;

namespace {

constexpr double kInch = 2.54;  // cm

std::string crlf(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '\n') out += '\r';
        out += c;
    }
    return out;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const size_t p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

// root -> a (along +X, axis 0 0 90: C = Rz(90), dof rx) -> b (along +Y, dof rz ry) -> c (no dof);
// root -> d (along -Y, no dof, leaf). Length unit 0.45 as in CMU: 0.45 units = 1 inch.
const char* kAsf =
    "# test skeleton\n"
    ":version 1.10\n:name T\n"
    ":units\n  mass 1.0\n  length 0.45\n  angle deg\n"
    ":documentation\n  free text : with colons\n"
    ":root\n   order TX TY TZ RX RY RZ\n   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n     id 1\n     name a\n     direction 1 0 0\n     length 0.45\n     axis 0 0 90  XYZ\n"
    "    dof rx\n    limits (-180.0 180.0)\n  end\n"
    "  begin\n     id 2\n     name b\n     direction 0 1 0\n     length 0.9\n     axis 0 0 0 XYZ\n"
    "    dof rz ry\n    limits (-10 10)\n           (-inf inf)\n  end\n"
    "  begin\n     id 3\n     name c\n     direction 0 0 1\n     length 0.45\n     axis 0 0 0 XYZ\n  end\n"
    "  begin\n     id 4\n     name d\n     direction 0 -2 0\n     length 0.45\n     axis 0 0 0 XYZ\n  end\n"
    ":hierarchy\n  begin\n    root a d\n    a b\n    b c\n  end\n";

std::string amc_frame(int n, const std::string& root, const std::string& a, const std::string& b) {
    return std::to_string(n) + "\nroot " + root + "\na " + a + "\nb " + b + "\n";
}

// World position of every joint and End Site (joints first, then End Sites in joint order).
std::vector<Eigen::Vector3d> points(const Bvh& bvh, int frame) {
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Quaterniond> q;
    bvh_forward_kinematics(bvh, frame, p, q);
    const size_t n = p.size();
    for (size_t j = 0; j < n; ++j)
        if (bvh.joints[j].has_end_site) p.push_back(p[j] + q[j] * bvh.joints[j].end_site);
    return p;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const char* what) {
    EXPECT_LT((a - b).norm(), 1e-9) << what << ": " << a.transpose() << " vs " << b.transpose();
}

template <class Fn>
void expect_error(Fn&& fn, const std::string& where, const std::string& why) {
    try {
        fn();
        FAIL() << "no error, expected " << where << " " << why;
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(where), std::string::npos) << m;
        EXPECT_NE(m.find(why), std::string::npos) << m;
    }
}
void expect_asf_error(const std::string& asf, const std::string& where, const std::string& why) {
    expect_error([&] { parse_asf(asf, "t.asf"); }, where, why);
}
void expect_amc_error(const std::string& amc, const std::string& where, const std::string& why) {
    const AsfSkeleton s = parse_asf(kAsf, "t.asf");
    expect_error([&] { amc_to_bvh(s, amc, "t.amc", 120, "t.asf"); }, where, why);
}

}  // namespace

TEST(AsfAmc, SkeletonBecomesBvhJointsAtTheStartOfTheirBones) {
    const AsfSkeleton s = parse_asf(crlf(kAsf), "t.asf");
    EXPECT_DOUBLE_EQ(s.length_unit, 0.45);
    ASSERT_EQ(s.bones.size(), 4u);
    EXPECT_EQ(s.bones[3].name, "d");
    EXPECT_NEAR(s.bones[3].direction.y(), -1.0, 1e-12);  // normalised
    const Bvh b = amc_to_bvh(s, crlf(":FULLY-SPECIFIED\n:DEGREES\n" + amc_frame(1, "0 0 0 0 0 0", "0", "0 0")), "t.amc");
    ASSERT_EQ(b.joints.size(), 5u);
    const char* names[] = {"root", "a", "b", "c", "d"};  // depth first, children in :hierarchy order
    const int parents[] = {-1, 0, 1, 2, 0};
    for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(b.joints[j].name, names[j]);
        EXPECT_EQ(b.joints[j].parent, parents[j]);
        EXPECT_EQ(b.joints[j].channels.size(), j == 0 ? 6u : 3u) << names[j];
    }
    EXPECT_EQ(b.num_channels, 18);
    EXPECT_EQ(b.joints[1].channels[0], BvhChannel::kZrot);
    expect_near(b.joints[1].offset, Eigen::Vector3d::Zero(), "a starts at the root");
    expect_near(b.joints[2].offset, Eigen::Vector3d(kInch, 0, 0), "b at the end of a (0.45 units = 1 inch)");
    expect_near(b.joints[3].offset, Eigen::Vector3d(0, 2 * kInch, 0), "c at the end of b");
    EXPECT_TRUE(b.joints[3].has_end_site);
    EXPECT_TRUE(b.joints[4].has_end_site);
    EXPECT_FALSE(b.joints[2].has_end_site);
    expect_near(b.joints[3].end_site, Eigen::Vector3d(0, 0, kInch), "c's End Site");
    EXPECT_EQ(b.num_frames(), 1);
    EXPECT_NEAR(b.fps(), 120.0, 1e-9);
    EXPECT_EQ(detect_joint_map(b), nullptr);  // not the CMU bone set
}

TEST(AsfAmc, LocalRotationIsAxisTimesDofsTimesAxisInverse) {
    const AsfSkeleton s = parse_asf(kAsf, "t.asf");
    // a: C = Rz(90), M = Rx(90): C M C^-1 = a rotation of 90 degrees about C x = +Y, which turns a's
    // +X bone to -Z. b: dof order rz ry, M = Ry(90) Rz(90) (rz applied first): b's +Y bone goes
    // by Rz(90) to -X, then by Ry(90) to +Z in a's frame, i.e. to +X in the world (after a's Ry(90)).
    const Bvh b = amc_to_bvh(s, amc_frame(1, "1 2 3 0 0 0", "90", "90 90"), "t.amc");
    const auto p = points(b, 0);
    const Eigen::Vector3d root(kInch / 0.45, 2 * kInch / 0.45, 3 * kInch / 0.45);
    expect_near(p[0], root, "root: translation in units of 1/0.45 inch");
    expect_near(p[2], root + Eigen::Vector3d(0, 0, -kInch), "b = end of a");
    expect_near(p[3], root + Eigen::Vector3d(0, 0, -kInch) + Eigen::Vector3d(2 * kInch, 0, 0), "c = end of b");
    // The other dof order gives another pose: rz after ry.
    AsfSkeleton swapped = s;
    std::swap(swapped.bones[1].dofs[0], swapped.bones[1].dofs[1]);
    const auto p2 = points(amc_to_bvh(swapped, amc_frame(1, "1 2 3 0 0 0", "90", "90 90"), "t.amc"), 0);
    EXPECT_GT((p2[3] - p[3]).norm(), 1.0);
    // Root rotation: order RX RY RZ = Rz Ry Rx; its children turn with it.
    const auto p3 = points(amc_to_bvh(s, amc_frame(1, "0 0 0 0 0 90", "0", "0 0"), "t.amc"), 0);
    expect_near(p3[2], Eigen::Vector3d(0, kInch, 0), "a's end after the root's Rz(90)");
}

TEST(AsfAmc, CrlfAndLfGiveTheSameMotion) {
    const std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n" + amc_frame(1, "1 2 3 10 20 30", "40", "50 60") +
                            amc_frame(2, "2 2 3 11 21 31", "41", "51 61");
    const Bvh lf = amc_to_bvh(parse_asf(kAsf), amc);
    const Bvh cr = amc_to_bvh(parse_asf(crlf(kAsf)), crlf(amc));
    ASSERT_EQ(lf.values.size(), cr.values.size());
    for (size_t i = 0; i < lf.values.size(); ++i) EXPECT_EQ(lf.values[i], cr.values[i]) << i;
}

TEST(AsfAmc, AnglesPast360AreWrappedAndChannelsStayContinuous) {
    const AsfSkeleton s = parse_asf(kAsf);
    const Bvh wrapped = amc_to_bvh(s, amc_frame(1, "0 0 0 536.738 -100.332 -188.682", "1887", "-725 361"));
    const Bvh plain = amc_to_bvh(s, amc_frame(1, "0 0 0 176.738 -100.332 171.318", "87", "-5 1"));
    const auto a = points(wrapped, 0), b = points(plain, 0);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-9) << i;
    for (double v : wrapped.values) EXPECT_LE(std::abs(v), 180.0 + 1e-9);
    // A root turning steadily about Y through 180 degrees: the Euler channel keeps counting (no
    // jump of 360 between frames), as the second drop's conversions have it.
    std::string amc;
    for (int f = 1; f <= 8; ++f) amc += amc_frame(f, "0 0 0 0 " + std::to_string(150 + 10 * f) + " 0", "0", "0 0");
    const Bvh turn = amc_to_bvh(s, amc);
    ASSERT_EQ(turn.num_frames(), 8);
    for (int f = 1; f < 8; ++f) EXPECT_LT(std::abs(turn.frame(f)[4] - turn.frame(f - 1)[4]), 30.0) << f;
}

TEST(AsfAmc, AxisOrderUnitsAndRadians) {
    // Per-bone axis with two angles: the order matters (XYZ = Rz Ry Rx, ZYX = Rx Ry Rz).
    const std::string xyz = replace(kAsf, "axis 0 0 90  XYZ", "axis 90 0 90 XYZ");
    const std::string zyx = replace(kAsf, "axis 0 0 90  XYZ", "axis 90 0 90 ZYX");
    const std::string amc = amc_frame(1, "0 0 0 0 0 0", "30", "0 0");
    const auto p1 = points(amc_to_bvh(parse_asf(xyz), amc), 0);
    const auto p2 = points(amc_to_bvh(parse_asf(zyx), amc), 0);
    EXPECT_GT((p1[2] - p2[2]).norm(), 0.5);
    // C = Rz(90) Rx(90) maps x to y: rx 30 rotates about +Y, turning a's +X bone 30 degrees towards -Z.
    const double r = std::numbers::pi / 6;
    expect_near(p1[2], Eigen::Vector3d(kInch * std::cos(r), 0, -kInch * std::sin(r)), "axis XYZ");

    // :units length 1 (inches) and angle rad (ASF axis in radians; AMC in radians by :RADIANS).
    std::string rad = replace(replace(kAsf, "length 0.45\n  angle deg", "length 1\n  angle rad"), "axis 0 0 90  XYZ",
                              "axis 0 0 1.5707963267948966 XYZ");
    const AsfSkeleton s = parse_asf(rad);
    EXPECT_FALSE(s.degrees);
    const Bvh b = amc_to_bvh(s, ":RADIANS\n" + amc_frame(1, "1 0 0 0 0 0", "1.5707963267948966", "0 0"));
    const auto p = points(b, 0);
    expect_near(p[0], Eigen::Vector3d(kInch, 0, 0), "root at 1 inch");
    expect_near(p[2], Eigen::Vector3d(kInch, 0, -0.45 * kInch), "a: 0.45 inches long, turned to -Z");
    // :DEGREES overrides the ASF's rad for the AMC values.
    const auto pd = points(amc_to_bvh(s, ":DEGREES\n" + amc_frame(1, "1 0 0 0 0 0", "90", "0 0")), 0);
    expect_near(pd[2], p[2], ":DEGREES");
}

TEST(AsfAmc, RootOrderAndOrientation) {
    // order RZ TX (a subset, another order), orientation about Z by 90 in axis ZYX.
    const std::string asf = replace(replace(kAsf, "order TX TY TZ RX RY RZ", "order RZ TX"), "axis XYZ\n   position 0 0 0\n   orientation 0 0 0",
                                    "axis ZYX\n   position 0.45 0 0\n   orientation 0 0 90");
    const AsfSkeleton s = parse_asf(asf);
    ASSERT_EQ(s.root_order.size(), 2u);
    EXPECT_EQ(s.root_order[0], AsfDof::kRz);
    const Bvh b = amc_to_bvh(s, amc_frame(1, "90 0.45", "0", "0 0"));
    const auto p = points(b, 0);
    expect_near(p[0], Eigen::Vector3d(2 * kInch, 0, 0), "root: position + TX");
    // C Rz(90) C^-1 = Rz(90) (C is about Z too): a's end from +X to +Y.
    expect_near(p[2], p[0] + Eigen::Vector3d(0, kInch, 0), "a turned by the root");
}

TEST(AsfAmc, TranslationAndLengthDofs) {
    // b gets tx (in its axis frame) and l (stretches b: c moves along b's direction); c is a leaf
    // with l, so it ends in a joint c_end.
    std::string asf = replace(kAsf, "dof rz ry\n    limits (-10 10)\n           (-inf inf)", "dof tx l");
    asf = replace(asf, "name c\n     direction 0 0 1\n     length 0.45\n     axis 0 0 0 XYZ\n",
                  "name c\n     direction 0 0 1\n     length 0.45\n     axis 0 0 0 XYZ\n    dof l\n");
    const AsfSkeleton s = parse_asf(asf);
    const Bvh b = amc_to_bvh(s, "1\nroot 0 0 0 0 0 0\na 0\nb 0.45 0.45\nc 0.9\n");
    ASSERT_EQ(b.joints.size(), 6u);
    EXPECT_EQ(b.joints[4].name, "c_end");  // right after its bone, depth-first
    EXPECT_EQ(b.joints[4].parent, 3);
    EXPECT_FALSE(b.joints[3].has_end_site);
    const auto p = points(b, 0);
    // b starts at a's end + tx (1 inch along X); c at b's start + (2 + 1) inches along Y.
    expect_near(p[2], Eigen::Vector3d(2 * kInch, 0, 0), "b translated");
    expect_near(p[3], Eigen::Vector3d(2 * kInch, 3 * kInch, 0), "c after b's l");
    expect_near(p[4], Eigen::Vector3d(2 * kInch, 3 * kInch, 3 * kInch), "c_end after c's l");
    // The Bvh survives write + read as a BVH file.
    const Bvh again = parse_bvh(format_bvh(b));
    std::vector<Eigen::Vector3d> q;
    std::vector<Eigen::Quaterniond> r;
    bvh_forward_kinematics(again, 0, q, r);
    ASSERT_EQ(again.joints.size(), b.joints.size());
    for (size_t i = 0; i < b.joints.size(); ++i) {
        const int k = again.index_of(b.joints[i].name);
        ASSERT_GE(k, 0) << b.joints[i].name;
        EXPECT_LT((q[size_t(k)] - p[i]).norm(), 1e-4) << b.joints[i].name;
    }
}

TEST(AsfAmc, MissingBonesKeepTheirValuesUnlessFullySpecified) {
    const AsfSkeleton s = parse_asf(kAsf);
    const Bvh b = amc_to_bvh(s, "7\nroot 0 0 0 0 0 0\na 30\nb 0 0\n8\nroot 1 0 0 0 0 0\n");
    ASSERT_EQ(b.num_frames(), 2);
    EXPECT_NEAR(b.frame(1)[0], kInch / 0.45, 1e-12);
    for (int c = 6; c < b.num_channels; ++c) EXPECT_NEAR(b.frame(1)[c], b.frame(0)[c], 1e-12) << c;
    expect_amc_error(":FULLY-SPECIFIED\n7\nroot 0 0 0 0 0 0\na 30\nb 0 0\n8\nroot 1 0 0 0 0 0\n", "t.amc:7:",
                     "frame 8 (line 6): no values for bone 'a'");
}

TEST(AsfAmc, BadAsfNamesFileLineAndExpectation) {
    expect_asf_error(replace(kAsf, "dof rz ry", "dof rz rq"), "t.asf:31:",
                     "bone 'b': expected 'dof' values rx ry rz tx ty tz l, got 'rq'");
    expect_asf_error(replace(kAsf, "dof rz ry", "dof rz rz"), "t.asf:31:", "'dof' 'rz' repeats");
    expect_asf_error(replace(kAsf, "length 0.9", "length -1"), "t.asf:", "expected a 'length' from 0 to 1e6, got '-1'");
    expect_asf_error(replace(kAsf, "length 0.9", "length nan"), "t.asf:", "expected a finite number, got 'nan'");
    expect_asf_error(replace(kAsf, "axis 0 0 90  XYZ", "axis 0 0 90 XYX"), "t.asf:", "expected an 'axis' order such as XYZ");
    expect_asf_error(replace(kAsf, "length 0.45\n  angle deg", "length 0.45\n  angle grad"), "t.asf:7:",
                     ":units angle: expected 'deg' or 'rad', got 'grad'");
    expect_asf_error(replace(kAsf, "length 0.45\n", "length 0\n"), "t.asf:6:", ":units length: expected a positive number");
    expect_asf_error(replace(kAsf, "order TX TY TZ RX RY RZ", "order TX TY TW"), "t.asf:", "expected TX, TY, TZ, RX, RY or RZ, got 'TW'");
    expect_asf_error(replace(kAsf, "limits (-10 10)\n           (-inf inf)", "limits (-10 10)"), "t.asf:",
                     "1 'limits' pairs; expected one per dof (2)");
    expect_asf_error(replace(kAsf, "    dof rx\n    limits (-180.0 180.0)\n  end\n", "    dof rx\n"), "t.asf:",
                     "bone 'a': expected 'end' before the next 'begin'");
    expect_asf_error(replace(kAsf, "name b", "name a"), "t.asf:", "bone 'a': the name repeats");
    expect_asf_error(replace(kAsf, "     length 0.45\n     axis 0 0 0 XYZ\n  end\n  begin\n     id 4",
                             "     axis 0 0 0 XYZ\n  end\n  begin\n     id 4"),
                     "t.asf:", "bone 'c': expected a 'length'");
    expect_asf_error(replace(kAsf, "    b c\n", "    b c\n    c a\n"), "t.asf:", "bone 'a' has a second parent");
    expect_asf_error(replace(kAsf, "root a d\n", "root d\n"), "t.asf:", "bone 'a' is in no line of :hierarchy");
    expect_asf_error(replace(kAsf, "root a d\n    a b\n    b c\n", "root d\n    a b\n    b c\n    c a\n"), "t.asf:",
                     "is not connected to root (a cycle in :hierarchy)");
    expect_asf_error(replace(kAsf, "    a b\n", "    a x\n"), "t.asf:", "expected a bone of :bonedata as a child, got 'x'");
    expect_asf_error(replace(kAsf, "     direction 1 0 0\n", "     direction 0 0 0\n"), "t.asf:", "'direction' is the zero vector");
    expect_asf_error(replace(kAsf, "     id 1\n", "     idx 1\n"), "t.asf:", "expected id, name, direction");
    expect_asf_error(replace(kAsf, "XYZ\n  end\n:hierarchy", "XYZ\n:hierarchy"), "t.asf:48:",
                     "bone 'd': expected 'end' before ':hierarchy'");
    const std::string no_end = std::string(kAsf).substr(0, std::string(kAsf).rfind("  end"));
    expect_asf_error(no_end, "t.asf:", ":hierarchy: expected 'end', found the end of the file");
    expect_asf_error(replace(kAsf, ":root\n   order", ":rooot\n   order"), "t.asf:", "no :root section");
}

// A :hierarchy of only 'begin' and 'end' left the children list empty, and finish() read its first
// entry (found by fuzz_asf_amc): now the bones are named as in no line of :hierarchy.
TEST(AsfAmc, EmptyHierarchyNamesTheBonesOutsideIt) {
    expect_asf_error(replace(kAsf, "  begin\n    root a d\n    a b\n    b c\n  end\n", "  begin\n  end\n"), "t.asf:",
                     "bone 'a' is in no line of :hierarchy");
}

TEST(AsfAmc, BadAmcNamesFileLineAndExpectation) {
    const std::string ok = ":FULLY-SPECIFIED\n:DEGREES\n" + amc_frame(1, "0 0 0 0 0 0", "0", "0 0");
    expect_amc_error(replace(ok, "b 0 0", "b 0"), "t.amc:6:", "bone 'b': 1 values; expected 2 (rz ry)");
    expect_amc_error(replace(ok, "b 0 0", "b 0 x"), "t.amc:6:", "bone 'b' value 2 (ry): expected a finite number, got 'x'");
    expect_amc_error(replace(ok, "b 0 0", "b 0 inf"), "t.amc:6:", "got 'inf'");
    expect_amc_error(replace(ok, "b 0 0", "q 0 0"), "t.amc:6:", "bone 'q': expected a bone of t.asf");
    expect_amc_error(replace(ok, "b 0 0", "d 0"), "t.amc:6:", "bone 'd': 1 values; expected 0 (it has no dof)");
    expect_amc_error(replace(ok, "b 0 0", "a 0"), "t.amc:6:", "bone 'a' twice in frame 1");
    expect_amc_error(ok + amc_frame(3, "0 0 0 0 0 0", "0", "0 0"), "t.amc:7:", "frame number 3 after frame 1; expected 2");
    expect_amc_error("root 0 0 0 0 0 0\n", "t.amc:1:", "expected a frame number before bone values");
    expect_amc_error(":FULLY-SPECIFIED\n", "t.amc:1:", "no frames");
    expect_amc_error(ok + ":RADIANS\n", "t.amc:7:", "after the first frame");
    expect_amc_error(":SOMETHING\n" + ok, "t.amc:1:", "expected :FULLY-SPECIFIED, :DEGREES or :RADIANS");
}

TEST(AsfAmc, LyingFilesCannotMakeItAllocateMuch) {
    // A skeleton of 999 bones without dof: a frame of the AMC costs ~5 bytes ("123\n") but would
    // make 3000 Bvh values. The reader stops at kMaxAmcValuesPerByte values per byte (+ 1e6).
    std::string asf = std::string(kAsf);
    std::string bones, hier = "    root a d";
    for (int i = 0; i < 995; ++i) {
        bones += "  begin\n     name x" + std::to_string(i) + "\n     direction 1 0 0\n     length 1\n  end\n";
        hier += " x" + std::to_string(i);
    }
    asf = replace(replace(asf, ":hierarchy", bones + ":hierarchy"), "    root a d", hier);
    const AsfSkeleton s = parse_asf(asf);
    EXPECT_EQ(s.bones.size(), 999u);
    std::string amc;
    for (int f = 1; f <= 3000; ++f) amc += std::to_string(f) + "\n";
    expect_error([&] { amc_to_bvh(s, amc, "t.amc"); }, "t.amc:", "per byte of the AMC");
    // More bones than kMaxAsfBones: refused while reading the ASF.
    std::string more;
    for (int i = 0; i < 10; ++i) more += "  begin\n     name z" + std::to_string(i) + "\n     direction 1 0 0\n     length 1\n  end\n";
    std::string many = replace(asf, ":hierarchy", more + ":hierarchy");
    expect_asf_error(many, "t.asf:", "more than 1000 bones");
    // Nesting deeper than kMaxAsfDepth.
    std::string chain = std::string(kAsf), links;
    bones.clear();
    for (int i = 0; i < 300; ++i) {
        bones += "  begin\n     name y" + std::to_string(i) + "\n     direction 1 0 0\n     length 1\n  end\n";
        links += "    ";
        if (i) {
            links += 'y';
            links += std::to_string(i - 1);
        } else {
            links += 'd';
        }
        links += " y" + std::to_string(i) + "\n";
    }
    chain = replace(replace(chain, ":hierarchy", bones + ":hierarchy"), "    b c\n", "    b c\n" + links);
    expect_asf_error(chain, "t.asf:", "deep; expected at most 256 levels");
}

TEST(AsfAmc, ReadMocapFindsTheSkeletonNextToTheMotion) {
    const fs::path dir = fs::temp_directory_path() / ("asf_amc_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                                      "_" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir / "one");
    fs::create_directories(dir / "two");
    auto write = [](const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; };
    const std::string amc = amc_frame(1, "0 0 0 0 0 0", "0", "0 0") + amc_frame(2, "0 0 0 0 0 0", "0", "0 0");
    write(dir / "one" / "whatever.asf", crlf(kAsf));
    write(dir / "one" / "take.amc", crlf(amc));
    EXPECT_EQ(fs::path(find_asf_for_amc((dir / "one" / "take.amc").string())).filename(), "whatever.asf");
    EXPECT_EQ(read_mocap((dir / "one" / "take.amc").string()).num_frames(), 2);
    // Several skeletons: the CMU and HDM05 names decide.
    write(dir / "two" / "13.asf", kAsf);
    write(dir / "two" / "14.asf", kAsf);
    write(dir / "two" / "HDM_bd.asf", kAsf);
    write(dir / "two" / "13_29.AMC", amc);
    write(dir / "two" / "HDM_bd_squat1Reps_001_120.amc", amc);
    write(dir / "two" / "99_01.amc", amc);
    EXPECT_EQ(fs::path(find_asf_for_amc((dir / "two" / "13_29.AMC").string())).filename(), "13.asf");
    EXPECT_EQ(fs::path(find_asf_for_amc((dir / "two" / "HDM_bd_squat1Reps_001_120.amc").string())).filename(), "HDM_bd.asf");
    EXPECT_TRUE(is_mocap_file((dir / "two" / "13_29.AMC").string()));
    EXPECT_FALSE(is_mocap_file((dir / "two" / "13.asf").string()));
    expect_error([&] { find_asf_for_amc((dir / "two" / "99_01.amc").string()); }, "99_01.amc: 3 .asf skeletons in",
                 "expected one .asf, or SS.asf for SS_TT.amc");
    expect_error([&] { read_mocap((dir / "two" / "13.asf").string()); }, "13.asf:", "expected its .amc motion file");
    expect_error([&] { read_mocap((dir / "two" / "x.c3d").string()); }, "x.c3d:", "expected .bvh or .amc");
    write(dir / "two" / "m.bvh", format_bvh(read_mocap((dir / "one" / "take.amc").string())));
    EXPECT_EQ(read_mocap((dir / "two" / "m.bvh").string()).joints.size(), 5u);
    fs::remove(dir / "one" / "whatever.asf");
    expect_error([&] { read_mocap((dir / "one" / "take.amc").string()); }, "take.amc: no .asf skeleton in", "expected one .asf");
    fs::remove_all(dir);
}

// The second drop's BVH conversions (cmu_amc2bvh/, hdm05_amc2bvh/) of the same AMC files: FK of
// the reader's Bvh and of the conversion agree within 0.01 cm on every joint and End Site of
// every frame. A sample by default (< 20 s); INTENTBODY_ASF_AMC_ALL=1 compares every file.
TEST(AsfAmcSharedData, AgreesWithTheSecondDropConversions) {
    const fs::path mocap = fs::path(INTENTBODY_SHARED_DIR) / "data" / "mocap";
    if (!fs::is_directory(mocap / "cmu_amc2bvh") || !fs::is_directory(mocap / "cmu_asfamc"))
        GTEST_SKIP() << mocap << " has no cmu_amc2bvh/ + cmu_asfamc/: shared mocap data not available";
    const char* all_env = std::getenv("INTENTBODY_ASF_AMC_ALL");
    const bool all = all_env && std::string(all_env) == "1";
    struct Pair {
        fs::path bvh, amc;
    };
    std::vector<Pair> pairs;
    for (const char* conv : {"cmu_amc2bvh", "hdm05_amc2bvh"}) {
        if (!fs::is_directory(mocap / conv)) continue;
        const fs::path raw = mocap / (std::string(conv) == "cmu_amc2bvh" ? "cmu_asfamc" : "hdm05_asfamc");
        for (const auto& e : fs::recursive_directory_iterator(mocap / conv)) {
            if (e.path().extension() != ".bvh") continue;
            const fs::path amc = raw / e.path().parent_path().filename() / (e.path().stem().string() + ".amc");
            pairs.push_back({e.path(), amc});
        }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.bvh < b.bvh; });
    ASSERT_GE(pairs.size(), 60u);
    std::vector<Pair> sample;
    for (size_t i = 0; i < pairs.size(); ++i) {
        const std::string s = pairs[i].bvh.stem().string();
        // Every subject's skeleton (the first file of each folder), 124_03 (AMC frames start at
        // 700) and the HDM05 clip; the rest only with INTENTBODY_ASF_AMC_ALL=1.
        if (all || i == 0 || pairs[i].bvh.parent_path() != pairs[i - 1].bvh.parent_path() || s == "124_03" ||
            s.rfind("HDM_", 0) == 0)
            sample.push_back(pairs[i]);
    }
    double worst = 0, worst_angle = 0;
    long frames = 0;
    std::string worst_at;
    for (const Pair& p : sample) {
        ASSERT_TRUE(fs::exists(p.amc)) << p.amc << ": the AMC of " << p.bvh << " is absent";
        const Bvh conv = read_bvh(p.bvh.string());
        const Bvh mine = read_mocap(p.amc.string());
        ASSERT_EQ(mine.joints.size(), conv.joints.size()) << p.amc;
        for (size_t j = 0; j < conv.joints.size(); ++j) {
            ASSERT_EQ(mine.joints[j].name, conv.joints[j].name) << p.amc;
            ASSERT_EQ(mine.joints[j].parent, conv.joints[j].parent) << p.amc;
            ASSERT_EQ(mine.joints[j].channels, conv.joints[j].channels) << p.amc << " " << conv.joints[j].name;
            ASSERT_EQ(mine.joints[j].has_end_site, conv.joints[j].has_end_site) << p.amc << " " << conv.joints[j].name;
        }
        ASSERT_EQ(mine.num_frames(), conv.num_frames()) << p.amc;
        EXPECT_NEAR(mine.frame_time, conv.frame_time, 1e-6) << p.amc;
        EXPECT_EQ(detect_joint_map(mine), detect_joint_map(conv)) << p.amc;
        for (int f = 0; f < conv.num_frames(); ++f) {
            const auto a = points(mine, f), b = points(conv, f);
            for (size_t i = 0; i < a.size(); ++i) {
                const double d = (a[i] - b[i]).norm();
                if (d > worst) {
                    worst = d;
                    worst_at = p.amc.filename().string() + " frame " + std::to_string(f) + " point " + std::to_string(i);
                }
            }
            // The channels too (the conversion has 4 decimals; angles compared modulo 360).
            for (int c = 0; c < conv.num_channels; ++c) {
                double d = std::abs(mine.frame(f)[c] - conv.frame(f)[c]);
                d = std::min(d, std::abs(std::fmod(d + 180.0, 360.0) - 180.0));
                worst_angle = std::max(worst_angle, d);
            }
        }
        frames += conv.num_frames();
    }
    std::printf("ASF/AMC vs second-drop BVH: %zu files, %ld frames, max FK difference %.6f cm (%s), max channel "
                "difference %.5f (mod 360)\n",
                sample.size(), frames, worst, worst_at.c_str(), worst_angle);
    EXPECT_LT(worst, 0.01) << worst_at;
}

// The third drop (HDM05 as raw ASF/AMC only) through the reader and the unchanged "asf" joint map
// and retarget(): every end effector meets its chain-scaled target within 1 cm.
TEST(AsfAmcSharedData, Hdm05RetargetsWithTheAsfJointMap) {
    const fs::path dir = fs::path(INTENTBODY_SHARED_DIR) / "data" / "mocap" / "hdm05_asfamc";
    const fs::path amc = dir / "mm" / "HDM_mm_kickLFront1Reps_019_120.amc";
    if (!fs::exists(amc)) GTEST_SKIP() << amc << " is absent: the shared mocap third drop is not available";
    const Bvh bvh = read_mocap(amc.string());
    const JointMap* map = detect_joint_map(bvh);
    ASSERT_NE(map, nullptr);
    EXPECT_EQ(map->name, "asf");
    RetargetStats st;
    const MotionClip clip = retarget(bvh, *map, {}, &st);
    EXPECT_EQ(clip.num_frames(), bvh.num_frames());
    EXPECT_GT(st.source_height_m, 1.2);
    EXPECT_LT(st.source_height_m, 2.0);
    for (int e = 0; e < 5; ++e) EXPECT_LT(st.max_error[e], 0.01) << "end effector " << e;
}
