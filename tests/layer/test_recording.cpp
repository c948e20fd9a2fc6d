// The input-recording CSV: round trip, comments, malformed lines reported with their line number,
// and a writer whose file always ends at a line boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "inference/recording.h"
#include "process.h"

using namespace intentbody;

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

}  // namespace
