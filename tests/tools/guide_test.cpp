// `intentbody calibrate --guide` (tools/guide.h): the plan of a session, the cut of the layer's
// stream into one clip per motion shown, and the whole command with a simulated user who sends
// what their headset and controllers do over UDP as the layer would, in real time.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <thread>

#include "guide.h"
#include "motion/operator_sim.h"
#include "support/process.h"
#include "view_page.h"

namespace ts = testing_support;
using namespace intentbody;

namespace {

guide::GuideOptions small_session() {
    guide::GuideOptions o;
    o.motions = {MotionClass::kRaiseBothHands, MotionClass::kLeanLeft, MotionClass::kSquat};
    o.repeats = 2;
    o.lead_in_s = 0.5;
    o.countdown_s = 0.5;
    return o;
}

double unix_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

layer::LivePacket packet_of(const TrackingSample& s, double runtime_t, double sent, uint32_t pid) {
    layer::LivePacket p;
    p.pid = pid;
    p.t = p.tracked_t = runtime_t;
    p.sent_unix_s = sent;
    p.flags = uint8_t(s.flags);
    const Pose* parts[3] = {&s.head, &s.left, &s.right};
    for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) p.tracked[k][c] = parts[k]->position[c];
        const Eigen::Quaternionf& q = parts[k]->orientation;
        p.tracked_q[k][0] = q.x(), p.tracked_q[k][1] = q.y(), p.tracked_q[k][2] = q.z(), p.tracked_q[k][3] = q.w();
    }
    std::snprintf(p.app, sizeof p.app, "guide-test");
    return p;
}

// A user who watches the plan: each motion expressed as `style` expresses it (operator_sim.h),
// starting when it is shown; at rest, in that expression's first pose, during the lead-in and
// countdowns. (One simulation of the whole timeline would not do: an operator's tempo, which
// stretches a clip, would put them seconds behind the page by the end.)
Recording user_expressing(const guide::GuidePlan& plan, const OperatorStyle& style, double rate_hz) {
    Recording user;
    for (int k = 0; k < int(plan.clips.size()); ++k) {
        const Recording one = simulate_operator(plan.clips[size_t(k)], style, OperatorMode::kSeated, SimOptions{rate_hz, unsigned(3 + k)});
        const double start = plan.motion_start_s(k);
        for (double t = user.samples.empty() ? 0.0 : user.samples.back().t + 1.0 / rate_hz; t < start; t += 1.0 / rate_hz) {
            user.samples.push_back(one.samples.front());
            user.samples.back().t = t;
        }
        for (TrackingSample s : one.samples) {
            s.t += start;
            if (s.t > user.samples.back().t) user.samples.push_back(s);
        }
    }
    return user;
}

}  // namespace

TEST(Guide, PlanShowsEachMotionAfterACountdownAndRepeatsThemAll) {
    const guide::GuideOptions o = small_session();
    const guide::GuidePlan plan = guide::make_plan(o);
    ASSERT_EQ(plan.clips.size(), 6u);
    EXPECT_EQ(plan.labels[0], "raise_both_hands");
    EXPECT_EQ(plan.labels[3], "raise_both_hands");  // all of them, then again
    EXPECT_EQ(plan.labels[5], "squat");
    ASSERT_EQ(plan.segments.size(), 1u + 2u * 6u);  // lead-in, then a countdown and a motion each
    int frames = int(std::lround(o.lead_in_s * o.fps));
    for (int k = 0; k < 6; ++k) {
        frames += int(std::lround(o.countdown_s * o.fps));
        EXPECT_NEAR(plan.motion_start_s(k), frames / o.fps, 1e-9) << k;
        frames += plan.clips[size_t(k)].num_frames();
        EXPECT_NEAR(plan.motion_end_s(k), frames / o.fps, 1e-9) << k;
    }
    EXPECT_EQ(plan.timeline.num_frames(), frames);
    // During a countdown the avatar stands in the coming motion's first pose; then it performs it.
    const int start = int(std::lround(plan.motion_start_s(1) * o.fps));
    EXPECT_TRUE(plan.timeline.root[size_t(start - 1)].isApprox(plan.clips[1].root[0]));
    for (int f = 0; f < plan.clips[1].num_frames(); ++f)
        ASSERT_TRUE(plan.timeline.root[size_t(start + f)].isApprox(plan.clips[1].root[size_t(f)])) << f;
    // A repeat is not a copy: amplitude and tempo vary.
    EXPECT_NE(plan.clips[0].num_frames(), plan.clips[3].num_frames());
    guide::GuideOptions none = o;
    none.motions.clear();
    EXPECT_THROW(guide::make_plan(none), std::invalid_argument);
}

TEST(Guide, SessionClipsTakeTheSamplesSentDuringEachMotionOnTheRuntimesClock) {
    const guide::GuidePlan plan = guide::make_plan(small_session());
    // The runtime clock runs 5000 s ahead of the wall clock; each body is sent 4 ms after its input.
    const double start = 1.8e9, ahead = 5000.0;
    guide::Capture cap;
    for (double t = 0; t < plan.duration_s(); t += 1.0 / 72) {
        TrackingSample s;
        s.flags = kAllValid;
        s.head.position = Eigen::Vector3f(0.f, 1.2f, float(-t));  // its z says when it was taken
        ASSERT_TRUE(cap.add(packet_of(s, ahead + start + t, start + t + 0.004, 7)));
        EXPECT_FALSE(cap.add(packet_of(s, ahead + start + t, start + t + 0.005, 7)));  // the same input again
    }
    EXPECT_FALSE(cap.add(packet_of(TrackingSample{}, 1.0, start, 8)));  // another app
    EXPECT_EQ(cap.other_streams_packets, 1);
    const auto clips = guide::session_clips(plan, cap, start);
    ASSERT_EQ(clips.size(), 6u);
    for (int k = 0; k < 6; ++k) {
        const DatasetClip& c = clips[size_t(k)];
        EXPECT_EQ(c.label, plan.labels[size_t(k)]);
        EXPECT_EQ(c.name, "guide_" + std::to_string(k) + "_" + c.label);
        const double length = plan.motion_end_s(k) - plan.motion_start_s(k);
        EXPECT_NEAR(double(c.input.samples.size()), length * 72, 1.5) << k;
        ASSERT_FALSE(c.input.samples.empty());
        EXPECT_NEAR(c.input.samples.front().t, 0.0, 1.0 / 72) << k;
        // Each sample's time from the motion's start is the time it was taken at, give or take the
        // send latency (which the wall clock cannot tell from the clocks' offset).
        for (const TrackingSample& s : c.input.samples)
            ASSERT_NEAR(-s.head.position.z() - plan.motion_start_s(k), s.t, 0.0045) << k;
    }
    // A motion during which the app sent nothing (paused, tracking lost) is named.
    guide::Capture gap;
    for (const TrackingSample& s : cap.samples)
        if (s.t - ahead - start < plan.motion_start_s(2) || s.t - ahead - start > plan.motion_end_s(2))
            gap.add(packet_of(s, s.t, s.t - ahead + 0.004, 7));
    try {
        guide::session_clips(plan, gap, start);
        FAIL() << "a motion without samples was accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("motion 3 (squat)"), std::string::npos) << e.what();
    }
}

// The command as a user meets it: the page is served, a simulated seated user (operator W2, whose
// style is far from the creators' and whom the shipped model serves worst: 6.5 cm on the classes,
// docs/results.md) sends head and hands as the layer's live view does while
// expressing each motion as it is shown, the session is kept and the model adapted to them.
TEST(CalibrateGuide, RecordsTheUsersExpressionFromTheStreamKeepsItAndAdapts) {
    const std::string dir = ts::make_temp_dir("calibrate-guide");
    constexpr int kUdp = 47811, kHttp = 8777;  // not the viewer tests' ports: ctest runs them side by side
    ts::ProcessResult guide_run;
    std::thread command([&] {
        guide_run = ts::run_process({INTENTBODY_CLI, "calibrate", "--guide", "--model", INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors",
                                     "--out", dir + "/me.adapt.safetensors", "--config", dir + "/intentbody.json",
                                     "--repeats", "1", "--countdown", "0.5", "--lead-in", "0.5",
                                     "--wait", "30", "--port", std::to_string(kUdp), "--http-port", std::to_string(kHttp), "--json"},
                                    {}, ts::make_temp_dir("calibrate-guide-run"), 180);
    });
    guide::GuideOptions o;  // the 11 classes once each
    o.repeats = 1;
    o.lead_in_s = o.countdown_s = 0.5;
    const guide::GuidePlan plan = guide::make_plan(o);
    const int shown = int(plan.clips.size());
    const OperatorStyle* w2 = find_operator("W2");
    ASSERT_NE(w2, nullptr);
    const Recording user = user_expressing(plan, *w2, 72.0);
    // The page, once the command serves it.
    std::string page;
    for (int i = 0; i < 100 && page.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const auto got = ts::run_process({"/bin/bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/" + std::to_string(kHttp) +
                                                           " 2>/dev/null || exit 1; printf 'GET / HTTP/1.0\\r\\n\\r\\n' >&3; cat <&3"},
                                         {}, dir, 10);
        if (got.exit_code == 0 && got.out.find("IntentBody calibration") != std::string::npos) page = got.out;
    }
    ASSERT_FALSE(page.empty()) << "the guide page was not served on 127.0.0.1:" << kHttp;
    // The user: every sample at its time, as the layer's worker sends them.
    const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(sock, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(kUdp);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    // Meanwhile, where Chromium is, the page as the user sees it a few seconds in.
    std::string dom;
    std::thread browser([&] {
        if (view::find_chromium().empty()) return;
        std::this_thread::sleep_for(std::chrono::seconds(4));
        try {
            dom = view::dump_dom("http://127.0.0.1:" + std::to_string(kHttp) + "/", "", 960, 600);
        } catch (const std::exception& e) {
            dom = e.what();
        }
    });
    const double t0 = unix_now();
    for (const TrackingSample& s : user.samples) {
        const double due = t0 + s.t - user.samples.front().t;
        if (const double wait = due - unix_now(); wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
        const layer::LivePacket p = packet_of(s, 7000.0 + s.t, unix_now(), 4242);
        ::sendto(sock, &p, sizeof p, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    // A little more standing still after the last motion, as a user would.
    for (int i = 0; i < 40; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(14));
        const layer::LivePacket p = packet_of(user.samples.back(), 7000.0 + user.samples.back().t + 0.014 * (i + 1), unix_now(), 4242);
        ::sendto(sock, &p, sizeof p, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    ::close(sock);
    command.join();
    browser.join();
    if (view::find_chromium().empty()) {
        std::printf("Chromium is absent (apt-get install chromium): the guide page was not checked in a browser\n");
    } else {
        // The countdown or the motion shown, by name, and the samples the page heard of.
        const size_t at = dom.find("<div id=\"caption\">");
        ASSERT_NE(at, std::string::npos) << dom.substr(0, 3000);
        const std::string caption = dom.substr(at + 18, dom.find("</div>", at) - at - 18);
        EXPECT_TRUE(caption.rfind("now: ", 0) == 0 || caption.rfind("next: ", 0) == 0) << caption;
        EXPECT_NE(dom.find("samples from your app"), std::string::npos);
    }
    ASSERT_EQ(guide_run.exit_code, 0) << guide_run.err << guide_run.out;
    const nlohmann::json r = nlohmann::json::parse(guide_run.out);
    std::printf("guided session: %d motions, %lld samples; the user's reaction delay %.2f s; check clips %.2f -> %.2f cm; "
                "adapted in %.2f s\n",
                r["motions_shown"].get<int>(), r["samples"].get<long long>(), r.value("user_delay_s", -1.0),
                r["base_check_mpjpe_cm"].get<double>(), r["adapted_check_mpjpe_cm"].get<double>(), r["seconds"].get<double>());
    EXPECT_TRUE(r["accepted"].get<bool>());
    EXPECT_LT(r["adapted_check_mpjpe_cm"].get<double>(), r["base_check_mpjpe_cm"].get<double>());
    EXPECT_EQ(r["motions_shown"].get<int>(), shown);
    EXPECT_GE(r["samples"].get<double>(), 0.95 * double(user.samples.size()));
    EXPECT_TRUE(ts::exists(dir + "/me.adapt.safetensors"));
    EXPECT_NE(ts::read_text(dir + "/intentbody.json").find("me.adapt.safetensors"), std::string::npos);
    // The session is kept: the stream as a recording and one dataset clip per motion shown, whose
    // input is what the user did while that motion played (the same samples, at the same times).
    const std::string session = dir + "/me-session";
    EXPECT_GE(read_recording(session + "/recording.csv").samples.size(), user.samples.size());
    const auto clips = load_dataset(session);
    ASSERT_EQ(int(clips.size()), shown);
    for (int k = 0; k < shown; ++k) {
        const DatasetClip& c = clips[size_t(k)];
        EXPECT_EQ(c.label, plan.labels[size_t(k)]);
        EXPECT_EQ(c.target.num_frames(), plan.clips[size_t(k)].num_frames());
        int same = 0;
        for (const TrackingSample& s : c.input.samples) {
            const double at = plan.motion_start_s(k) + s.t;  // in the user's own recording
            const auto near = std::min_element(user.samples.begin(), user.samples.end(), [&](const auto& a, const auto& b) {
                return std::abs(a.t - at) < std::abs(b.t - at);
            });
            same += (near->head.position - s.head.position).norm() < 1e-4f ? 1 : 0;
        }
        EXPECT_GE(same, int(0.9 * double(c.input.samples.size()))) << c.name << ": samples at the user's own times";
    }
}
