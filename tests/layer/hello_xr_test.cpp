// Khronos' hello_xr (Debian libopenxr-utils 1.0.20), unmodified, through the loader with our layer
// as an implicit layer and core validation stacked, on the mock runtime with Vulkan on Mesa's
// lavapipe. It must quit by itself with 0 after the mock requests exit, submit valid frames,
// see its hands where the script puts them, and the layer must record the scripted head/hands.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "support/app_harness.h"
#include "support/script_check.h"

using namespace testing_support;

namespace {

constexpr int kExitAfterFrames = 320;

struct Trace {
    long long first_display_time = 0;
    std::vector<long long> frame_times;  // endframe display times
    int frames_with_projection = 0;
    struct Locate {
        std::string action, hand;
        long long time;
        Eigen::Vector3f p;
        Eigen::Quaternionf q;
    };
    std::vector<Locate> locates;
};

Trace read_trace(const std::string& text) {
    Trace t;
    std::istringstream in(text);
    std::string word;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        ls >> word;
        if (word == "first_display_time") {
            ls >> t.first_display_time;
        } else if (word == "endframe") {
            long long time;
            std::string k1, k2;
            int layers, views;
            ls >> time >> k1 >> layers >> k2 >> views;
            t.frame_times.push_back(time);
            if (layers == 1 && views == 2) ++t.frames_with_projection;
        } else if (word == "locate") {
            Trace::Locate l;
            float q[4];
            ls >> l.action >> l.hand >> l.time >> l.p.x() >> l.p.y() >> l.p.z() >> q[0] >> q[1] >> q[2] >> q[3];
            l.q = Eigen::Quaternionf(q[3], q[0], q[1], q[2]);
            t.locates.push_back(l);
        }
    }
    return t;
}

class HelloXr : public ::testing::TestWithParam<const char*> {};

TEST_P(HelloXr, RunsThroughTheLayerOnTheMockWithVulkan) {
    if (!std::filesystem::exists("/usr/bin/hello_xr")) GTEST_SKIP() << "hello_xr not installed (Debian libopenxr-utils)";
    const std::string icd = lavapipe_icd();
    if (icd.empty()) GTEST_SKIP() << "Mesa's lavapipe Vulkan driver is not installed (Debian mesa-vulkan-drivers)";
    const std::string dir = make_temp_dir("helloxr-script");
    const intentbody::Recording script = make_script();
    intentbody::write_recording(dir + "/script.csv", script);
    AppRun run;
    run.validation = true;
    run.mock_config = R"({"paced": false, "loop": false, "exit_after_frames": )" + std::to_string(kExitAfterFrames) +
                      R"(, "script": ")" + dir + R"(/script.csv", "trace": "trace.txt"})";
    run.env = {{"VK_ICD_FILENAMES", icd}, {"VK_DRIVER_FILES", icd}};
    const AppResult r = run_app(run, "helloxr", {"/usr/bin/hello_xr", "-g", GetParam()});
    ASSERT_FALSE(r.process.timed_out) << "hello_xr did not quit:\n" << r.process.out.substr(0, 4000);
    ASSERT_EQ(r.process.exit_code, 0) << r.process.out.substr(0, 4000) << r.process.err.substr(0, 4000);
    EXPECT_NE(r.process.err.find("[intentbody] info: active in 'HelloXR'"), std::string::npos) << r.process.err;
    EXPECT_EQ(count_lines_starting(r.process.out, "[VALID_ERROR"), 0) << r.process.out.substr(0, 4000);
    EXPECT_EQ(r.process.err.find("rejected"), std::string::npos) << "the mock rejected a call:\n" << r.process.err;

    const Trace t = read_trace(read_text(r.dir + "/trace.txt"));
    std::printf("hello_xr -g %s: %zu frames ended, %d with one stereo projection layer\n", GetParam(), t.frame_times.size(),
                t.frames_with_projection);
    EXPECT_GE(int(t.frame_times.size()), 300);
    EXPECT_GE(t.frames_with_projection, 290);

    // hello_xr's own hand spaces (its action "hand_pose") are where the script puts the hands.
    int hand_locates = 0;
    double max_mm = 0, max_deg = 0;
    for (const auto& l : t.locates) {
        if (l.action != "hand_pose") continue;
        const auto e = script_at(script, double(l.time - t.first_display_time) * 1e-9);
        const bool left = l.hand == "/user/hand/left";
        if (!(e.flags & (left ? intentbody::kLeftValid : intentbody::kRightValid))) continue;
        const intentbody::Pose& want = left ? e.left : e.right;
        max_mm = std::max(max_mm, 1000.0 * double((l.p - want.position).norm()));
        max_deg = std::max(max_deg, angle_deg(l.q, want.orientation));
        ++hand_locates;
    }
    std::printf("hello_xr hand cubes: %d locations, max %.4f mm / %.5f deg from the script\n", hand_locates, max_mm, max_deg);
    EXPECT_GE(hand_locates, 500);
    EXPECT_LE(max_mm, 1.0);
    EXPECT_LE(max_deg, 0.1);

    // The layer's recording holds the scripted head and hands for those frames.
    ASSERT_TRUE(exists(r.recording)) << r.process.err;
    const auto rec = intentbody::read_recording(r.recording);
    const Agreement a = compare_recording(rec, script, t.frame_times, t.first_display_time);
    std::printf("layer recording in hello_xr: %zu samples, max %.4f mm / %.5f deg\n", a.samples, a.max_mm, a.max_deg);
    EXPECT_GE(a.samples, 300u);
    EXPECT_EQ(a.flag_mismatches, 0) << a.first_problem;
    EXPECT_LE(a.off_frame, 2);  // hello_xr syncs before xrWaitFrame: at most the edges are off the list
    EXPECT_LE(a.max_mm, 1.0);
    EXPECT_LE(a.max_deg, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Graphics, HelloXr, ::testing::Values("Vulkan2", "Vulkan"));

}  // namespace
