// Reading recordings from disk: an app that died mid-write leaves an unfinished last line; the
// samples before it load, and the line is noted. Everything else stays an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "estimator/recording.h"

using namespace intentbody;

namespace {

const std::string kRow = "0.0,0,1.6,0,0,0,0,1,-0.2,1,-0.3,0,0,0,1,0.2,1,-0.3,0,0,0,1,7";

std::string row(int i) { return std::to_string(i * 0.1) + kRow.substr(3); }

std::string write_temp(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / ("ib_rec_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

std::string error_of(const std::string& path) {
    try {
        read_recording(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(RecordingFile, UnfinishedLastLineKeepsTheSamplesBefore) {
    const std::string body = std::string(kRecordingHeader) + "\n" + row(0) + "\n" + row(1) + "\n" + row(2) + "\n";
    for (const std::string& tail : {row(3).substr(0, 30), row(3).substr(0, row(3).size() - 1), std::string("0.3")}) {
        const std::string path = write_temp("cut.csv", body + tail);
        Recording r;
        ASSERT_NO_THROW(r = read_recording(path)) << tail;
        EXPECT_EQ(r.samples.size(), 3u) << tail;
        EXPECT_EQ(r.partial_last_line, 5u) << tail;
        EXPECT_NE(partial_line_note(r, path).find(path + ":5: unfinished last line left out"), std::string::npos);
    }
    // A whole last line without its line end is a sample.
    const Recording whole = read_recording(write_temp("whole.csv", body + row(3)));
    EXPECT_EQ(whole.samples.size(), 4u);
    EXPECT_EQ(whole.partial_last_line, 0u);
    EXPECT_EQ(partial_line_note(whole, "x"), "");
}

TEST(RecordingFile, BadLinesThatEndInALineEndStayErrors) {
    const std::string h = std::string(kRecordingHeader) + "\n";
    EXPECT_NE(error_of(write_temp("mid.csv", h + row(0) + "\n0.1,0,1\n" + row(2) + "\n")).find("mid.csv:3: expected 23 columns, found 3"),
              std::string::npos);
    EXPECT_NE(error_of(write_temp("last.csv", h + row(0) + "\n0.1,0,1\n")).find("last.csv:3: expected 23 columns, found 3"),
              std::string::npos);
    // The in-memory parser stays strict unless asked.
    EXPECT_THROW(parse_recording(h + row(0) + "\n0.1,0,1", "r.csv"), std::runtime_error);
    EXPECT_EQ(parse_recording(h + row(0) + "\n0.1,0,1", "r.csv", true).samples.size(), 1u);
}

TEST(RecordingFile, DirectoryIsNamed) {
    const std::string dir = std::filesystem::temp_directory_path().string();
    EXPECT_NE(error_of(dir).find(dir + ": is a directory, not a recording CSV file"), std::string::npos);
}
