// The input-recording CSV: round trip, comments, malformed lines reported with their line number,
// and a writer whose file always ends at a line boundary.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "estimator/recording.h"
#include "layer/recorder.h"
#include "layer/tracking_buffer.h"
#include "support/process.h"

using namespace intentbody;
using namespace intentbody::layer;

namespace {

// kRow with field `i` (0-based) replaced.
std::string row_with(int i, const std::string& value);

std::string error_of(const std::string& text) {
    try {
        parse_recording(text, "r.csv");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

const std::string kRow = "0.0,0,1.6,0,0,0,0,1,-0.2,1,-0.3,0,0,0,1,0.2,1,-0.3,0,0,0,1,7";

std::string row_with(int i, const std::string& value) {
    std::vector<std::string> f;
    size_t start = 0;
    for (size_t p; (p = kRow.find(',', start)) != std::string::npos; start = p + 1) f.push_back(kRow.substr(start, p - start));
    f.push_back(kRow.substr(start));
    f[i] = value;
    std::string out;
    for (size_t k = 0; k < f.size(); ++k) out += (k ? "," : "") + f[k];
    return out;
}

TEST(RecordingCsv, RoundTripKeepsValuesAndComments) {
    Recording rec;
    rec.comments = {"source=test", "operator=7"};
    for (int i = 0; i < 50; ++i) {
        TrackingSample s;
        s.t = 100.0 + i / 90.0;
        s.head.position = {0.01f * i, 1.6f, -0.002f * i};
        s.head.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(0.02f * i, Eigen::Vector3f::UnitY()));
        s.left.position = {-0.3f, 1.0f + 0.001f * i, -0.2f};
        s.right.orientation = Eigen::Quaternionf(Eigen::AngleAxisf(-0.03f * i, Eigen::Vector3f::UnitX()));
        s.flags = i % 8;
        rec.samples.push_back(s);
    }
    const std::string dir = testing_support::make_temp_dir("csv");
    write_recording(dir + "/r.csv", rec);
    const Recording back = read_recording(dir + "/r.csv");
    EXPECT_EQ(back.comments, rec.comments);
    ASSERT_EQ(back.samples.size(), rec.samples.size());
    for (size_t i = 0; i < rec.samples.size(); ++i) {
        const auto& a = rec.samples[i];
        const auto& b = back.samples[i];
        EXPECT_NEAR(b.t, a.t - rec.samples[0].t, 1e-6);  // t counts from the first sample
        EXPECT_LT((a.head.position - b.head.position).norm(), 2e-6f);
        EXPECT_LT((a.left.position - b.left.position).norm(), 2e-6f);
        EXPECT_LT(a.head.orientation.angularDistance(b.head.orientation), 1e-5f);
        EXPECT_LT(a.right.orientation.angularDistance(b.right.orientation), 1e-5f);
        EXPECT_EQ(a.flags, b.flags);
    }
    EXPECT_EQ(testing_support::read_text(dir + "/r.csv").find(kRecordingHeader), std::string("#source=test\n#operator=7\n").size());
}

TEST(RecordingCsv, MalformedLinesNameFileLineAndExpectation) {
    const std::string h = std::string(kRecordingHeader) + "\n";
    EXPECT_EQ(error_of("t,x\n" + kRow), "r.csv:1: expected the header line '" + std::string(kRecordingHeader) + "'");
    EXPECT_EQ(error_of("#c\n" + h + kRow + "\n0.1,0,1"), "r.csv:4: expected 23 columns, found 3");
    EXPECT_NE(error_of(h + "0.0,0,abc" + kRow.substr(9)).find("r.csv:2: column 3 is 'abc'"), std::string::npos);
    EXPECT_NE(error_of(h + kRow + ",9").find("r.csv:2: expected 23 columns, found more"), std::string::npos);
    EXPECT_NE(error_of(h + "0.5" + kRow.substr(3) + "\n" + kRow).find("r.csv:3: t goes backwards"), std::string::npos);
    EXPECT_NE(error_of(h + kRow.substr(0, kRow.size() - 1) + "9").find("r.csv:2: flags is 9"), std::string::npos);
    EXPECT_NE(error_of(h + row_with(7, "0")).find("r.csv:2: quaternion 1 has norm 0"), std::string::npos);
    EXPECT_NE(error_of(h + row_with(2, "nan")).find("r.csv:2: column 3 is 'nan', expected a finite number"), std::string::npos);
    EXPECT_NE(error_of(h + row_with(2, "1e39")).find("r.csv:2: column 3 is '1e39', expected a finite number (within float range)"),
              std::string::npos);  // finite as a double, infinite as the float it is stored in
    EXPECT_EQ(error_of(h + row_with(2, "1.5")), "");
    EXPECT_NE(error_of("").find("no header line"), std::string::npos);
}

TEST(RecordingCsv, CommentsAnywhereAndCrlfAreAccepted) {
    const Recording r = parse_recording("#a\r\n" + std::string(kRecordingHeader) + "\r\n#b\r\n" + kRow + "\r\n", "x");
    EXPECT_EQ(r.comments.size(), 2u);
    EXPECT_EQ(r.samples.size(), 1u);
}

TEST(RecordingCsv, WriterLeavesWholeLinesAfterEachFlush) {
    const std::string dir = testing_support::make_temp_dir("csvw");
    RecordingWriter w;
    std::string err;
    ASSERT_TRUE(w.open(dir + "/w.csv", {"source=writer"}, &err)) << err;
    TrackingSample s;
    s.flags = kAllValid;
    for (int i = 0; i < 10; ++i) {
        s.t = i * 0.01;
        w.append(s);
        if (i == 4) {
            ASSERT_TRUE(w.flush());
            // What a crash right now would leave: parseable, 5 samples.
            EXPECT_EQ(read_recording(dir + "/w.csv").samples.size(), 5u);
        }
    }
    w.append_comment("note=end");
    w.close();
    const Recording r = read_recording(dir + "/w.csv");
    EXPECT_EQ(r.samples.size(), 10u);
    EXPECT_EQ(r.comments.back(), "note=end");
    EXPECT_FALSE(w.open("/nonexistent-dir/w.csv", {}, &err));
    EXPECT_NE(err.find("/nonexistent-dir/w.csv: cannot create"), std::string::npos);
}

TrackingSample sample_at(double t) {
    TrackingSample s;
    s.t = t;
    s.head.position = {0.f, 1.6f, 0.f};
    s.flags = kAllValid;
    return s;
}

// A file size limit stands in for a full disk: a write that crosses it is cut short (EFBIG, with
// SIGXFSZ ignored) exactly as one that fills the disk is (ENOSPC).
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        getrlimit(RLIMIT_FSIZE, &old_);
        rlimit lim = old_;
        lim.rlim_cur = bytes;
        ok_ = setrlimit(RLIMIT_FSIZE, &lim) == 0;
    }
    ~FileSizeLimit() { lift(); }
    void lift() {
        if (lifted_) return;
        setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
        lifted_ = true;
    }
    bool ok() const { return ok_; }

private:
    rlimit old_{};
    void (*old_handler_)(int) = SIG_DFL;
    bool ok_ = false, lifted_ = false;
};

TEST(RecordingCsv, WriteCutShortByAFullDiskLeavesNoBrokenLineInTheMiddle) {
    const std::string dir = testing_support::make_temp_dir("csvfull");
    const std::string path = dir + "/full.csv";
    RecordingWriter w;
    std::string err;
    ASSERT_TRUE(w.open(path, {"source=writer"}, &err)) << err;
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(w.append(sample_at(i * 0.01)));
    ASSERT_TRUE(w.flush());
    const size_t size = testing_support::read_text(path).size();
    {
        FileSizeLimit full(size + 100);  // the disk fills up 100 bytes into the next line
        ASSERT_TRUE(full.ok());
        for (int i = 5; i < 10; ++i) ASSERT_TRUE(w.append(sample_at(i * 0.01)));
        EXPECT_FALSE(w.flush());
        // What a crash now leaves: the whole lines before, the cut line reported as unfinished.
        const Recording now = read_recording(path);
        EXPECT_EQ(now.samples.size(), 5u);
        EXPECT_EQ(now.partial_last_line, 8u);
    }  // space again
    for (int i = 10; i < 15; ++i) ASSERT_TRUE(w.append(sample_at(i * 0.01)));
    EXPECT_TRUE(w.flush());
    w.close();
    Recording r;
    ASSERT_NO_THROW(r = read_recording(path));
    EXPECT_EQ(r.partial_last_line, 0u);
    ASSERT_EQ(r.samples.size(), 15u);
    for (size_t i = 0; i < r.samples.size(); ++i) EXPECT_NEAR(r.samples[i].t, i * 0.01, 1e-6);
}

TEST(RecordingCsv, WriterRefusesSamplesTheReaderWouldRefuse) {
    const std::string dir = testing_support::make_temp_dir("csvrefuse");
    RecordingWriter w;
    std::string err;
    ASSERT_TRUE(w.open(dir + "/r.csv", {}, &err)) << err;
    EXPECT_TRUE(w.append(sample_at(10.0)));
    EXPECT_TRUE(w.append(sample_at(10.5)));
    EXPECT_FALSE(w.append(sample_at(10.2)));  // t going backwards
    EXPECT_TRUE(w.append(sample_at(10.5)));   // the same t again is fine
    TrackingSample nan = sample_at(11.0);
    nan.left.position.x() = std::nanf("");
    EXPECT_FALSE(w.append(nan));
    TrackingSample zero_quaternion = sample_at(11.0);
    zero_quaternion.right.orientation.coeffs().setZero();
    EXPECT_FALSE(w.append(zero_quaternion));  // the reader refuses a norm away from 1
    TrackingSample bad_flags = sample_at(11.0);
    bad_flags.flags = 9;
    EXPECT_FALSE(w.append(bad_flags));
    EXPECT_TRUE(w.append(sample_at(11.0)));
    w.close();
    Recording r;
    ASSERT_NO_THROW(r = read_recording(dir + "/r.csv"));
    ASSERT_EQ(r.samples.size(), 4u);
    EXPECT_NEAR(r.samples[3].t, 1.0, 1e-6);

    Recording backwards;
    backwards.samples = {sample_at(1.0), sample_at(0.5)};
    try {
        write_recording(dir + "/b.csv", backwards);
        ADD_FAILURE() << "write_recording wrote t going backwards";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(dir + "/b.csv: sample 2 not written"), std::string::npos) << e.what();
    }
}

// docs/formats.md: a crash loses at most the last half second. The recorder writes what it drains
// (every 50 ms) straight away, so samples are on disk well within that.
TEST(Recorder, SamplesReachTheFileWithinAFewDrainIntervals) {
    const std::string dir = testing_support::make_temp_dir("recorder");
    const std::string path = dir + "/rec.csv";
    auto buffer = std::make_unique<TrackingBuffer>();
    Recorder rec(*buffer);
    std::string err;
    ASSERT_TRUE(rec.start(path, {"source=test"}, &err)) << err;
    for (int i = 0; i < 9; ++i) buffer->push(sample_at(100.0 + i / 90.0));
    const auto start = std::chrono::steady_clock::now();
    size_t on_disk = 0;
    while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(450)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        on_disk = read_recording(path).samples.size();
        if (on_disk == 9) break;
    }
    const double waited_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(on_disk, 9u) << "after " << waited_ms << " ms";
    EXPECT_LT(waited_ms, 4 * Recorder::kDrainIntervalMs);
    rec.stop();
    EXPECT_EQ(rec.samples_written(), 9u);
    EXPECT_EQ(rec.samples_lost(), 0u);
    EXPECT_EQ(read_recording(path).samples.size(), 9u);
}

// A sample the writer refuses (its t goes backwards) is counted lost, not written.
TEST(Recorder, RefusedSamplesAreCountedLostNotWritten) {
    const std::string dir = testing_support::make_temp_dir("recorder5");
    const std::string path = dir + "/rec.csv";
    auto buffer = std::make_unique<TrackingBuffer>();
    Recorder rec(*buffer);
    std::string err;
    ASSERT_TRUE(rec.start(path, {"source=test"}, &err)) << err;
    for (int i = 0; i < 5; ++i) buffer->push(sample_at(20.0 + i / 90.0));
    buffer->push(sample_at(19.0));  // backwards
    for (int i = 5; i < 8; ++i) buffer->push(sample_at(20.0 + i / 90.0));
    rec.stop();
    EXPECT_EQ(rec.samples_written(), 8u);
    EXPECT_EQ(rec.samples_lost(), 1u);
    EXPECT_EQ(read_recording(path).samples.size(), 8u);
}

// The recorder writes each sample it drains once, in order, with its values, t counted from the
// first one, and one xr_time_origin_ns comment giving that first sample's XrTime.
TEST(Recorder, WritesEachSampleOnceWithItsValuesAndOneTimeOrigin) {
    const std::string dir = testing_support::make_temp_dir("recorder4");
    const std::string path = dir + "/rec.csv";
    auto buffer = std::make_unique<TrackingBuffer>();
    Recorder rec(*buffer);
    std::string err;
    ASSERT_TRUE(rec.start(path, {"source=test"}, &err)) << err;
    auto moving = [](int i) {
        TrackingSample s = sample_at(100.0 + i / 90.0);
        s.head.position = {0.01f * float(i), 1.6f, -0.02f * float(i)};
        s.left.position = {-0.3f, 1.f + 0.005f * float(i), -0.2f};
        s.flags = i % 3 ? kAllValid : kHeadValid;
        return s;
    };
    for (int i = 0; i < 12; ++i) buffer->push(moving(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(2 * Recorder::kDrainIntervalMs));
    for (int i = 12; i < 20; ++i) buffer->push(moving(i));
    rec.stop();
    EXPECT_EQ(rec.samples_written(), 20u);
    const Recording r = read_recording(path);
    ASSERT_EQ(r.samples.size(), 20u);
    int origins = 0;
    for (const std::string& c : r.comments)
        if (c.rfind("xr_time_origin_ns=", 0) == 0) {
            ++origins;
            EXPECT_EQ(c, "xr_time_origin_ns=100000000000");
        }
    EXPECT_EQ(origins, 1);
    for (int i = 0; i < 20; ++i) {
        const TrackingSample want = moving(i);
        const TrackingSample& got = r.samples[size_t(i)];
        EXPECT_NEAR(got.t, i / 90.0, 1e-6) << i;
        EXPECT_LT((got.head.position - want.head.position).norm(), 1e-5f) << i;
        EXPECT_LT((got.left.position - want.left.position).norm(), 1e-5f) << i;
        EXPECT_EQ(got.flags, want.flags) << i;
    }
}

}  // namespace

namespace {

// Two apps (or two instances in one app) configured with the same "record" path: the second
// recorder must not truncate and overwrite the file the first is writing.
TEST(Recorder, AFileAnotherRecorderIsWritingIsLeftAlone) {
    const std::string dir = testing_support::make_temp_dir("recorder2");
    const std::string path = dir + "/rec.csv";
    auto first_buffer = std::make_unique<TrackingBuffer>(), second_buffer = std::make_unique<TrackingBuffer>();
    Recorder first(*first_buffer), second(*second_buffer);
    std::string err;
    ASSERT_TRUE(first.start(path, {"source=first"}, &err)) << err;
    for (int i = 0; i < 30; ++i) first_buffer->push(sample_at(10.0 + i / 90.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    ASSERT_TRUE(second.start(path, {"source=second"}, &err)) << err;
    for (int i = 0; i < 20; ++i) second_buffer->push(sample_at(50.0 + i / 90.0));
    for (int i = 30; i < 60; ++i) first_buffer->push(sample_at(10.0 + i / 90.0));
    second.stop();
    first.stop();
    const Recording a = read_recording(path);
    EXPECT_EQ(a.comments.front(), "source=first");
    EXPECT_EQ(a.samples.size(), 60u);
    const std::string other = dir + "/rec-p" + std::to_string(static_cast<long>(getpid())) + ".csv";
    ASSERT_TRUE(testing_support::exists(other));
    const Recording b = read_recording(other);
    EXPECT_EQ(b.comments.front(), "source=second");
    EXPECT_EQ(b.samples.size(), 20u);
    // Once the first recording has ended its file may be recorded over again (a new take).
    Recorder third(*second_buffer);
    ASSERT_TRUE(third.start(path, {"source=third"}, &err)) << err;
    third.stop();
    EXPECT_EQ(read_recording(path).comments.front(), "source=third");
}

}  // namespace

namespace {

// Deleted while recording (a clean-up script, a user clearing a folder): without a file to go to
// every further sample would be written into the unlinked file and vanish.
TEST(Recorder, AFileDeletedWhileRecordingIsCreatedAgainForTheRest) {
    const std::string dir = testing_support::make_temp_dir("recorder3");
    const std::string path = dir + "/rec.csv";
    auto buffer = std::make_unique<TrackingBuffer>();
    Recorder rec(*buffer);
    std::string err;
    ASSERT_TRUE(rec.start(path, {"source=test"}, &err)) << err;
    for (int i = 0; i < 10; ++i) buffer->push(sample_at(10.0 + i / 90.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    ASSERT_EQ(std::remove(path.c_str()), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    for (int i = 10; i < 25; ++i) buffer->push(sample_at(10.0 + i / 90.0));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    rec.stop();
    ASSERT_TRUE(testing_support::exists(path));
    const Recording r = read_recording(path);
    EXPECT_EQ(r.comments.front(), "source=test");
    EXPECT_EQ(r.samples.size(), 15u);
    // The new file says so and has its own time origin: the XrTime of its first sample.
    int continued = 0, origins = 0;
    for (const std::string& c : r.comments) {
        if (c.rfind("continued=", 0) == 0) ++continued;
        if (c.rfind("xr_time_origin_ns=", 0) == 0) {
            ++origins;
            EXPECT_EQ(std::stoll(c.substr(18)), std::llround((10.0 + 10 / 90.0) * 1e9)) << c;
        }
    }
    EXPECT_EQ(continued, 1);
    EXPECT_EQ(origins, 1);
    if (!r.samples.empty()) {
        EXPECT_NEAR(r.samples.front().t, 0.0, 1e-9);
    }
}

}  // namespace
