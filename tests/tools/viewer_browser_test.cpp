// The 3D page in a real browser (issue 16): headless Chromium opens a replay that `intentbody eval
// --save` wrote and the page reports, per joint, the pixel it projects to and whether the avatar
// is drawn there (tools/viewer/viewer.js, <pre id="probe">). The avatar is drawn, it moves between
// two frames, and the page's error readout is the evaluator's MPJPE for that clip. Skipped, saying
// so, where Chromium is absent (CI installs it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <sstream>
#include <thread>

#include "support/process.h"
#include "view_page.h"

namespace ts = testing_support;
using namespace intentbody;

namespace {

struct Probe {
    int frame = -1;
    double mpjpe_cm = -1;
    std::map<std::string, std::array<int, 3>> joints;  // "track joint" -> x, y, drawn
};

Probe probe_of(const std::string& dom, const std::string& id = "probe") {
    const std::string tag = "<pre id=\"" + id + "\">";
    const size_t a = dom.find(tag), b = dom.find("</pre>", a);
    EXPECT_NE(a, std::string::npos) << dom.substr(0, 2000);
    Probe p;
    if (a == std::string::npos) return p;
    std::istringstream in(dom.substr(a + tag.size(), b - a - tag.size()));
    for (std::string line; std::getline(in, line);) {
        std::istringstream l(line);
        std::string what;
        l >> what;
        if (what == "frame") l >> p.frame;
        if (what == "mpjpe_cm") l >> p.mpjpe_cm;
        if (what == "joint") {
            std::string track, joint;
            std::array<int, 3> v{};
            l >> track >> joint >> v[0] >> v[1] >> v[2];
            p.joints[track + " " + joint] = v;
        }
    }
    return p;
}

ts::ProcessResult cli(const std::vector<std::string>& args, const std::string& dir) {
    std::vector<std::string> argv = {INTENTBODY_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    return ts::run_process(argv, {}, dir);
}

}  // namespace

TEST(ViewerInBrowser, ReplayOfAnEvaluationIsDrawnMovesAndReadsTheEvaluatorsError) {
    if (view::find_chromium().empty()) GTEST_SKIP() << "Chromium is absent (apt-get install chromium): browser test skipped";
    const std::string dir = ts::make_temp_dir("viewer-browser");
    const auto eval = cli({"eval", "--model", INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors", "--data",
                           "builtin:seated:1:7:W1", "--save", dir + "/replays", "--json"}, dir);
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    const std::string clip = "W1_seated_raise_both_hands_0";
    double expected = -1;
    const nlohmann::json report = nlohmann::json::parse(eval.out);
    for (const auto& c : report["per_clip"])
        if (c["name"] == clip) expected = c["mpjpe_cm"].get<double>();
    ASSERT_GT(expected, 0.0) << "no clip " << clip << " in the report";
    const auto page = cli({"view", "--open", dir + "/replays/" + clip + ".json", "--out", dir + "/page.html"}, dir);
    ASSERT_EQ(page.exit_code, 0) << page.err << page.out;

    const Probe a = probe_of(view::dump_dom(dir + "/page.html", "frame=10", 960, 600));
    const Probe b = probe_of(view::dump_dom(dir + "/page.html", "frame=60", 960, 600));
    ASSERT_EQ(a.frame, 10);
    ASSERT_EQ(b.frame, 60);
    ASSERT_EQ(a.joints.size(), 50u);  // 25 joints of the estimate and of the truth
    int drawn = 0, moved = 0;
    for (const auto& [name, v] : a.joints) {
        drawn += v[2];
        const auto& w = b.joints.at(name);
        moved += std::hypot(w[0] - v[0], w[1] - v[1]) > 5.0 ? 1 : 0;
    }
    EXPECT_GE(drawn, 45) << "of 50 joints, drawn where they project";
    EXPECT_GE(moved, 4) << "joints that moved more than 5 px from frame 10 to 60 (both hands go up)";
    // The readout: the evaluator's figure for this clip (positions stored to 0.1 mm).
    EXPECT_NEAR(a.mpjpe_cm, expected, 0.01);
    // And the PNG the command line renders from it.
    const auto png = cli({"view", "--open", dir + "/replays/" + clip + ".json", "--out", dir + "/frame.png", "--frame", "30"}, dir);
    ASSERT_EQ(png.exit_code, 0) << png.err;
    EXPECT_TRUE(ts::exists(dir + "/frame.png"));
    EXPECT_EQ(ts::read_text(dir + "/frame.png").substr(1, 3), "PNG");
}

// Export: a GIF and an MP4 of a range of an evaluation's replay from the command line, headless.
// Decoded back by ffmpeg: the right size and number of pictures, the avatar drawn (pixels unlike the
// background in the 3D area: about 1700 of them) and moving (first and last picture differ there at
// about 1700 pixels; none when the page draws one frame throughout).
TEST(ViewerInBrowser, ExportsAGifAndAnMp4OfARangeThatShowTheAvatarMoving) {
    if (view::find_chromium().empty()) GTEST_SKIP() << "Chromium is absent (apt-get install chromium): browser test skipped";
    if (view::find_ffmpeg().empty()) GTEST_SKIP() << "ffmpeg is absent (apt-get install ffmpeg): export test skipped";
    const std::string dir = ts::make_temp_dir("viewer-export");
    const auto eval = cli({"eval", "--model", INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors", "--data",
                           "builtin:seated:1:7:W1", "--save", dir + "/replays"}, dir);
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    const std::string replay = dir + "/replays/W1_seated_raise_both_hands_0.json";
    constexpr int kW = 480, kH = 270;
    struct Case {
        std::string out, fps;
        int pictures;  // frames 10..50 every 30/fps-th
    };
    for (const Case& c : {Case{"range.gif", "15", 21}, Case{"range.mp4", "30", 41}}) {
        SCOPED_TRACE(c.out);
        const auto made = cli({"view", "--open", replay, "--out", dir + "/" + c.out, "--from", "10", "--to", "50", "--fps", c.fps,
                               "--width", std::to_string(kW), "--pixels-high", std::to_string(kH)},
                              dir);
        ASSERT_EQ(made.exit_code, 0) << made.err << made.out;
        EXPECT_NE(made.out.find(std::to_string(c.pictures) + " pictures"), std::string::npos) << made.out;
        const auto raw = ts::run_process({view::find_ffmpeg(), "-v", "error", "-i", dir + "/" + c.out, "-f", "rawvideo",
                                          "-pix_fmt", "rgb24", "-"},
                                         {}, dir);
        ASSERT_EQ(raw.exit_code, 0) << raw.err;
        constexpr size_t kPicture = size_t(kW) * kH * 3;
        ASSERT_EQ(raw.out.size(), kPicture * size_t(c.pictures)) << "pictures of " << kW << "x" << kH;
        // The 3D area: below the title, legend and error readout (to y = 60), above the error curve
        // and the time (from 70 px above the bottom).
        auto px = [&](int picture, int x, int y, int k) { return int(uint8_t(raw.out[picture * kPicture + (size_t(y) * kW + x) * 3 + k])); };
        int drawn = 0, changed = 0;
        for (int y = 62; y < kH - 72; ++y)
            for (int x = 0; x < kW; ++x) {
                int off_bg = 0, diff = 0;
                for (int k = 0; k < 3; ++k) {
                    off_bg += std::abs(px(0, x, y, k) - (k == 0 ? 0x20 : k == 1 ? 0x23 : 0x2a));
                    diff += std::abs(px(0, x, y, k) - px(c.pictures - 1, x, y, k));
                }
                drawn += off_bg > 90 ? 1 : 0;  // brighter than the background and the grid
                changed += diff > 60 ? 1 : 0;
            }
        EXPECT_GE(drawn, 500) << "pixels of the avatar in the first picture";
        EXPECT_GE(changed, 300) << "pixels that changed from the first picture to the last (both hands go up)";
    }
    // Out of range and misplaced options are refused, saying which.
    const auto bad = cli({"view", "--open", replay, "--out", dir + "/x.png", "--from", "3"}, dir);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("--from goes with a .gif or .mp4"), std::string::npos) << bad.err;
}

// Live: the demo app runs through loader + layer + mock runtime with "live_view" on, `intentbody
// view --live` serves the page, and Chromium on that page draws the demo's avatar and sees it move
// (the 5th body received against the 40th).
TEST(ViewerInBrowser, LivePageShowsARunningAppsAvatar) {
    if (view::find_chromium().empty()) GTEST_SKIP() << "Chromium is absent (apt-get install chromium): browser test skipped";
    const std::string dir = ts::make_temp_dir("viewer-live");
    const std::string build = INTENTBODY_BINARY_DIR;
    ts::ProcessResult server, demo;
    // Each child in its own folder (run_process keeps its stdout and stderr there).
    std::thread serve([&] { server = cli({"view", "--live", "--seconds", "34"}, ts::make_temp_dir("viewer-live-server")); });
    std::this_thread::sleep_for(std::chrono::seconds(1));
    ts::write_text(dir + "/mock.json", "{\"script\": \"" INTENTBODY_SOURCE_DIR "/tools/demo_client/data/seated_input_H2.csv\", "
                                       "\"rate_hz\": 90, \"paced\": true, \"loop\": true}");
    std::thread app([&] {
        demo = ts::run_process({build + "/tools/intentbody-demo", "--frames", "2700", "--body", dir + "/demo", "--model",
                                INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors"},
                               {{"HOME", dir}, {"XDG_CONFIG_DIRS", dir + "/none"}, {"XDG_CONFIG_HOME", dir + "/none"},
                                {"XDG_DATA_HOME", dir + "/none"}, {"XDG_DATA_DIRS", build + "/share"},
                                {"XR_RUNTIME_JSON", build + "/tests/mock_runtime/mock_runtime.json"},
                                {"INTENTBODY_MOCK_CONFIG", dir + "/mock.json"}},
                               ts::make_temp_dir("viewer-live-app"), 120);
    });
    std::this_thread::sleep_for(std::chrono::seconds(3));
    std::string dom;
    try {
        dom = view::dump_dom("http://127.0.0.1:8765/", "", 960, 600);
    } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
    }
    app.join();
    serve.join();
    EXPECT_EQ(demo.exit_code, 0) << demo.err;
    EXPECT_EQ(server.exit_code, 0) << server.err;
    EXPECT_NE(server.out.find("live view: open http://127.0.0.1:8765/"), std::string::npos) << server.out;
    EXPECT_NE(dom.find("intentbody-demo"), std::string::npos) << "the stream is named after the app";
    const Probe a = probe_of(dom, "probe"), b = probe_of(dom, "probe-later");
    ASSERT_EQ(a.joints.size(), 25u);
    ASSERT_EQ(b.joints.size(), 25u);
    EXPECT_GT(b.frame, a.frame) << "bodies counted by the layer";
    int drawn = 0, moved = 0;
    for (const auto& [name, v] : a.joints) {
        drawn += v[2];
        const auto& w = b.joints.at(name);
        moved += std::hypot(w[0] - v[0], w[1] - v[1]) > 2.0 ? 1 : 0;
    }
    EXPECT_GE(drawn, 22) << "of 25 joints, drawn where they project";
    EXPECT_GE(moved, 1) << "joints that moved more than 2 px between the 5th and the 40th body";
}
