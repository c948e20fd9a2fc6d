// `intentbody view` (tools/cmd_view.cpp) and the SVG sheet it shares with the demo (tools/sheet_svg.h).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>

#include "motion/bvh.h"
#include "motion/motion_library.h"
#include "motion/operator_sim.h"
#include "motion/retarget.h"
#include "sheet_svg.h"
#include "tools/demo_client/fb_joint_side.h"
#include "support/process.h"

using namespace intentbody;
namespace ts = testing_support;

namespace {

ts::ProcessResult run_cli(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {INTENTBODY_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    return ts::run_process(argv, {}, ts::make_temp_dir("cli-cwd"));
}

// Well-formed XML as far as a sheet goes: one root element, tags closed in order, attribute
// values quoted, '<' only in markup, '&' only as an entity. "" when fine, else what is wrong.
std::string xml_problem(const std::string& s) {
    std::vector<std::string> open;
    size_t i = 0, roots = 0;
    auto name_at = [&](size_t& k) {
        const size_t b = k;
        while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '-' || s[k] == '_' ||
                                s[k] == ':' || s[k] == '.'))
            ++k;
        return s.substr(b, k - b);
    };
    auto entity_ok = [&](size_t k) {
        const size_t semi = s.find(';', k);
        if (semi == std::string::npos || semi - k > 8) return false;
        for (size_t c = k + 1; c < semi; ++c)
            if (!std::isalnum(static_cast<unsigned char>(s[c])) && s[c] != '#') return false;
        return semi > k + 1;
    };
    while (i < s.size()) {
        if (s[i] == '&' && !entity_ok(i)) return "bare '&' at " + std::to_string(i);
        if (s[i] != '<') {
            if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root at " + std::to_string(i);
            ++i;
            continue;
        }
        if (s.compare(i, 2, "<?") == 0 || s.compare(i, 4, "<!--") == 0) {
            const size_t e = s.find(s[i + 1] == '?' ? "?>" : "-->", i);
            if (e == std::string::npos) return "unterminated declaration or comment";
            i = e + 2;
            continue;
        }
        if (s.compare(i, 2, "</") == 0) {
            size_t k = i + 2;
            const std::string name = name_at(k);
            if (open.empty() || open.back() != name) return "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">");
            if (k >= s.size() || s[k] != '>') return "bad end tag </" + name;
            open.pop_back();
            i = k + 1;
            continue;
        }
        size_t k = i + 1;
        const std::string name = name_at(k);
        if (name.empty()) return "'<' not starting a tag at " + std::to_string(i);
        if (open.empty() && roots++ > 0) return "second root element <" + name + ">";
        while (true) {
            while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
            if (k >= s.size()) return "unterminated <" + name;
            if (s[k] == '>' || s.compare(k, 2, "/>") == 0) break;
            const std::string attr = name_at(k);
            if (attr.empty() || k + 1 >= s.size() || s[k] != '=' || (s[k + 1] != '"' && s[k + 1] != '\''))
                return "bad attribute in <" + name + "> at " + std::to_string(k);
            const char q = s[k + 1];
            const size_t e = s.find(q, k + 2);
            if (e == std::string::npos) return "unterminated attribute " + attr;
            for (size_t c = k + 2; c < e; ++c) {
                if (s[c] == '<') return "'<' in attribute " + attr;
                if (s[c] == '&' && !entity_ok(c)) return "bare '&' in attribute " + attr;
            }
            k = e + 1;
        }
        if (s[k] == '>') {
            open.push_back(name);
            i = k + 1;
        } else {
            i = k + 2;
        }
    }
    if (!open.empty()) return "<" + open.back() + "> not closed";
    if (roots != 1) return "no root element";
    return "";
}

size_t count(const std::string& s, const std::string& what) {
    size_t n = 0;
    for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
    return n;
}

// The frame groups of a sheet, each as its text.
std::vector<std::string> frame_groups(const std::string& svg) {
    std::vector<std::string> out;
    for (size_t p = svg.find("<g class=\"frame\""); p != std::string::npos; p = svg.find("<g class=\"frame\"", p + 1))
        out.push_back(svg.substr(p, svg.find("</g>", p) - p));
    return out;
}

// Avatar bones drawn in one frame group (both views): lines with the bone stroke width.
size_t bone_lines(const std::string& group) { return count(group, "stroke-width=\"2\""); }

std::string avatar_bvh_fixture(const std::string& dir, MotionClass c = MotionClass::kSquat) {
    const std::string path = dir + "/squat.bvh";
    write_bvh(path, avatar_bvh_from_clip(generate_motion(c, {})));
    return path;
}

}  // namespace

TEST(SheetSvg, WellFormedCheckerCatchesBrokenXml) {
    // The checker the view tests rely on must be able to say no.
    EXPECT_EQ(xml_problem("<svg a=\"1\"><g><line/></g></svg>\n"), "");
    EXPECT_NE(xml_problem("<svg><g></svg>"), "");
    EXPECT_NE(xml_problem("<svg a=1></svg>"), "");
    EXPECT_NE(xml_problem("<svg><text>a & b</text></svg>"), "");
    EXPECT_NE(xml_problem("<svg></svg><svg></svg>"), "");
    EXPECT_NE(xml_problem("<svg>"), "");
}

TEST(SheetSvg, OneGroupPerFrameAndEscapedText) {
    sheet::Sheet s;
    s.title = "a <b> & c";
    s.frames.resize(3);
    s.frames[1].bones.push_back({Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0, 0), sheet::Side::kLeft, false});
    s.frames[2].has_tracked = true;
    s.frames[2].tracked.flags = kHeadValid | kRightValid;
    const std::string svg = sheet::to_svg(s);
    EXPECT_EQ(xml_problem(svg), "") << svg;
    const auto groups = frame_groups(svg);
    ASSERT_EQ(groups.size(), 3u);
    EXPECT_EQ(bone_lines(groups[0]), 0u);
    EXPECT_EQ(count(groups[1], "stroke=\"#2b6cd6\" stroke-width=\"2\""), 2u);  // front and side view
    EXPECT_EQ(count(groups[2], "fill=\"#2ca02c\""), 2u);                       // head, both views
    EXPECT_EQ(count(groups[2], "fill=\"#ff9f1c\""), 2u);                       // right hand only
    EXPECT_NE(svg.find("a &lt;b&gt; &amp; c"), std::string::npos);
    EXPECT_EQ(sheet::evenly_spaced(100, 4), (std::vector<size_t>{12, 37, 62, 87}));
    EXPECT_EQ(sheet::evenly_spaced(3, 8), (std::vector<size_t>{0, 1, 2}));
}

TEST(ViewCommand, AvatarBvhGivesNFramesOfTheAvatar) {
    const std::string dir = ts::make_temp_dir("view");
    const std::string bvh = avatar_bvh_fixture(dir);
    const auto r = run_cli({"view", "--bvh", bvh, "--out", dir + "/sheet.svg", "--frames", "5"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string svg = ts::read_text(dir + "/sheet.svg");
    EXPECT_EQ(xml_problem(svg), "");
    const auto groups = frame_groups(svg);
    ASSERT_EQ(groups.size(), 5u);
    for (const auto& g : groups) {
        EXPECT_EQ(bone_lines(g), 2u * 24u);  // 24 bones of the 25-joint avatar, front and side
        EXPECT_EQ(count(g, "r=\"4\""), 2u);  // the head joint circled in both views
        EXPECT_EQ(count(g, "stroke=\"#2b6cd6\""), count(g, "stroke=\"#d63a2b\""));  // as many left as right bones
    }
    EXPECT_NE(svg.find("avatar BVH"), std::string::npos);
    EXPECT_NE(r.out.find("5 frames of " + bvh), std::string::npos) << r.out;
}

TEST(ViewCommand, FewerFramesThanAskedForGivesEveryFrame) {
    const std::string dir = ts::make_temp_dir("view");
    Bvh b = avatar_bvh_from_clip(generate_motion(MotionClass::kTwist, {}));
    write_bvh(dir + "/short.bvh", bvh_frames(b, 0, 3));
    const auto r = run_cli({"view", "--bvh", dir + "/short.bvh", "--out", dir + "/sheet.svg"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(frame_groups(ts::read_text(dir + "/sheet.svg")).size(), 3u);
}

TEST(ViewCommand, RetargetsABuiltInRig) {
    const std::string cmu = INTENTBODY_SHARED_DIR "/data/mocap/cmu/02/02_01.bvh";
    if (!std::filesystem::exists(cmu)) GTEST_SKIP() << cmu << " not available";
    const std::string dir = ts::make_temp_dir("view");
    write_bvh(dir + "/cmu.bvh", bvh_frames(read_bvh(cmu), 0, 60));
    const auto r = run_cli({"view", "--bvh", dir + "/cmu.bvh", "--out", dir + "/sheet.svg", "--frames", "4"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string svg = ts::read_text(dir + "/sheet.svg");
    EXPECT_EQ(xml_problem(svg), "");
    const auto groups = frame_groups(svg);
    ASSERT_EQ(groups.size(), 4u);
    for (const auto& g : groups) EXPECT_EQ(bone_lines(g), 48u);
    EXPECT_NE(svg.find("rig cgspeed_daz"), std::string::npos);
}

TEST(ViewCommand, RecordingWithTheShippedModelDrawsTheBodyBesideTheTrackedPoints) {
    const std::string dir = ts::make_temp_dir("view");
    const Recording rec = simulate_operator(generate_motion(MotionClass::kLeanLeft, {}), default_operators()[0],
                                            OperatorMode::kSeated);
    write_recording(dir + "/rec.csv", rec);
    const auto r = run_cli({"view", "--recording", dir + "/rec.csv", "--model",
                            INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors", "--out", dir + "/sheet.svg",
                            "--frames", "4"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string svg = ts::read_text(dir + "/sheet.svg");
    EXPECT_EQ(xml_problem(svg), "");
    const auto groups = frame_groups(svg);
    ASSERT_EQ(groups.size(), 4u);
    for (const auto& g : groups) {
        EXPECT_EQ(bone_lines(g), 48u);
        EXPECT_EQ(count(g, "fill=\"#2ca02c\""), 2u);  // tracked head
        EXPECT_EQ(count(g, "fill=\"#ff9f1c\""), 4u);  // tracked hands
    }
    EXPECT_NE(svg.find("seated-intent, user height 1.70 m"), std::string::npos);
}

TEST(ViewCommand, RecordingAloneDrawsTheTrackedPoints) {
    const std::string dir = ts::make_temp_dir("view");
    Recording rec = simulate_operator(generate_motion(MotionClass::kSquat, {}), default_operators()[0],
                                      OperatorMode::kDirect);
    for (auto& s : rec.samples) s.flags = kHeadValid | kLeftValid;  // right hand lost
    write_recording(dir + "/rec.csv", rec);
    const auto r = run_cli({"view", "--recording", dir + "/rec.csv", "--out", dir + "/sheet.svg", "--frames", "6"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string svg = ts::read_text(dir + "/sheet.svg");
    EXPECT_EQ(xml_problem(svg), "");
    const auto groups = frame_groups(svg);
    ASSERT_EQ(groups.size(), 6u);
    for (const auto& g : groups) {
        EXPECT_EQ(bone_lines(g), 0u);
        EXPECT_EQ(count(g, "fill=\"#2ca02c\""), 2u);
        EXPECT_EQ(count(g, "fill=\"#ff9f1c\""), 2u);  // the left hand only
    }
}

TEST(ViewCommand, BadInputFailsNamingTheFile) {
    const std::string dir = ts::make_temp_dir("view");
    const std::string out = dir + "/sheet.svg";
    auto expect_fail = [&](const std::vector<std::string>& args, int code, const std::string& message) {
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, code) << message << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_FALSE(ts::exists(out)) << message;
    };
    expect_fail({"view", "--bvh", dir + "/missing.bvh", "--out", out}, 1, dir + "/missing.bvh: cannot open");
    ts::write_text(dir + "/broken.bvh", "HIERARCHY\nROOT hip\n{\n  OFFSET 0 0\n");
    expect_fail({"view", "--bvh", dir + "/broken.bvh", "--out", out}, 1, dir + "/broken.bvh:");
    ts::write_text(dir + "/two_joints.bvh",
                   "HIERARCHY\nROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
                   "Xrotation Yrotation\n  JOINT arm\n  {\n    OFFSET 10 0 0\n    CHANNELS 3 Zrotation Xrotation "
                   "Yrotation\n    End Site\n    {\n      OFFSET 5 0 0\n    }\n  }\n}\nMOTION\nFrames: 1\n"
                   "Frame Time: 0.0333333\n0 100 0 0 0 0 0 0 0\n");
    expect_fail({"view", "--bvh", dir + "/two_joints.bvh", "--out", out}, 1,
                dir + "/two_joints.bvh: unknown skeleton (root 'hip')");
    ts::write_text(dir + "/rec.csv", "t,head_px\n");
    expect_fail({"view", "--recording", dir + "/rec.csv", "--out", out}, 1, dir + "/rec.csv:1: expected the header line");
    write_recording(dir + "/empty.csv", Recording{});
    expect_fail({"view", "--recording", dir + "/empty.csv", "--out", out}, 1, dir + "/empty.csv: no samples");
    write_recording(dir + "/good.csv", simulate_operator(generate_motion(MotionClass::kSquat, {}),
                                                         default_operators()[0], OperatorMode::kSeated));
    ts::write_text(dir + "/model.safetensors", "not a model");
    expect_fail({"view", "--recording", dir + "/good.csv", "--model", dir + "/model.safetensors", "--out", out}, 1,
                dir + "/model.safetensors: ");
    const std::string bvh = avatar_bvh_fixture(dir);
    expect_fail({"view", "--bvh", bvh, "--out", dir + "/no/such/dir/sheet.svg"}, 1,
                dir + "/no/such/dir/sheet.svg: cannot create");
    expect_fail({"view", "--bvh", bvh, "--out", out, "--frames", "0"}, 2, "--frames is '0'");
    expect_fail({"view", "--bvh", bvh, "--out", out, "--frames", "3x"}, 2, "--frames is '3x'");
    expect_fail({"view", "--bvh", bvh, "--recording", dir + "/good.csv", "--out", out}, 2, "usage: intentbody view");
    expect_fail({"view", "--bvh", bvh}, 2, "usage: intentbody view");
    expect_fail({"view", "--recording", dir + "/good.csv", "--model", dir + "/model.safetensors", "--mode", "sitting",
                 "--out", out},
                2, "--mode is 'sitting'");
}

TEST(ViewCommand, ModelOnARecordingWithoutTheHeadSaysSo) {
    const std::string dir = ts::make_temp_dir("view");
    Recording rec = simulate_operator(generate_motion(MotionClass::kSquat, {}), default_operators()[0],
                                      OperatorMode::kSeated);
    for (auto& s : rec.samples) s.flags = kLeftValid | kRightValid;  // headset never tracked
    write_recording(dir + "/nohead.csv", rec);
    const auto r = run_cli({"view", "--recording", dir + "/nohead.csv", "--model",
                            INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors", "--out", dir + "/sheet.svg"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(dir + "/nohead.csv: the head is not tracked in any of the " + std::to_string(rec.samples.size()) +
                         " samples"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(ts::exists(dir + "/sheet.svg"));
}

// The demo's sheet colours the FB/META joints by index (a user facing +Z had a grey left side
// when the colour also asked for the joint to be left of the root).
TEST(SheetSvg, DemoColoursEveryLeftAndRightJointByItsIndex) {
    using sheet::Side;
    for (uint32_t j : {8u, 10u, 12u, 18u, 43u, 70u, 76u}) EXPECT_EQ(demo::fb_joint_side(j), Side::kLeft) << j;
    for (uint32_t j : {13u, 17u, 44u, 69u, 77u, 83u}) EXPECT_EQ(demo::fb_joint_side(j), Side::kRight) << j;
    for (uint32_t j : {0u, 1u, 5u, 7u}) EXPECT_EQ(demo::fb_joint_side(j), Side::kCentre) << j;
    EXPECT_TRUE(demo::fb_joint_is_finger(18));
    EXPECT_FALSE(demo::fb_joint_is_finger(12));
}

// A sheet of one or two frames was 190 or 360 px wide: the title (file, model, mode, user height)
// and the legend were cut off.
TEST(SheetSvg, WideEnoughForItsTitleAndLegend) {
    sheet::Sheet s;
    s.title = "IntentBody view: " + std::string(120, 'x') + "; model m.safetensors (seated-intent, user height 1.70 m)";
    s.subtitle = sheet::kLegend;
    s.frames.resize(1);
    const std::string svg = sheet::to_svg(s);
    const size_t at = svg.find("width=\"");
    ASSERT_NE(at, std::string::npos);
    const double width = std::stod(svg.substr(at + 7));
    EXPECT_GE(width, 7.0 * s.title.size()) << svg.substr(0, 200);
    EXPECT_GE(width, 5.5 * s.subtitle.size());
}
