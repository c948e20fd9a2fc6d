// The `intentbody` command's option parsing, run as a child process: a missing or malformed value
// is a usage error (exit 2) naming the option and what it takes, never std::stoi's "stoi", a
// crash or a silent fallback.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/process.h"

namespace {
namespace ts = testing_support;

ts::ProcessResult run_cli(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {INTENTBODY_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    return ts::run_process(argv, {}, ts::make_temp_dir("cli-opt"));
}

void expect_usage_error(const std::vector<std::string>& args, const std::string& message) {
    const auto r = run_cli(args);
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err.find("stoi"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("stod"), std::string::npos) << r.err;
}

}  // namespace

TEST(CliOptions, SynthNumbersAreCheckedBeforeAnythingRuns) {
    const std::string out = ts::make_temp_dir("cli-synth") + "/ds";
    const std::vector<std::string> base = {"synth", "--out", out, "--mocap", "none", "--operators", "C1"};
    auto with = [&](std::initializer_list<std::string> extra) {
        std::vector<std::string> a = base;
        a.insert(a.end(), extra);
        return a;
    };
    expect_usage_error(with({"--builtin", "abc"}), "--builtin is 'abc', expected a whole number from 0 to 1000");  // was "stoi"
    expect_usage_error(with({"--builtin", "-3"}), "--builtin is '-3'");  // was an empty dataset
    expect_usage_error(with({"--rate", "0"}), "--rate is '0', expected a number from 1 to 2000");  // was a segfault
    expect_usage_error(with({"--fps", "-1"}), "--fps is '-1'");  // was vector::_M_fill_insert
    expect_usage_error(with({"--seed", "-1"}), "--seed is '-1'");  // was seed 4294967295
    expect_usage_error(with({"--augment", "2x"}), "--augment is '2x'");
    expect_usage_error(with({"--latency-ms", "2000"}), "--latency-ms is '2000', expected a number from 0 to 1000");
    expect_usage_error(with({"--mode"}), "--mode: expected a value after it");  // was "both", silently
    expect_usage_error(with({"--classes", "--builtin", "1"}), "--classes: expected a value after it");
    EXPECT_FALSE(std::filesystem::exists(out));

    const auto none = run_cli(with({"--builtin", "0"}));
    EXPECT_EQ(none.exit_code, 1) << none.err;
    EXPECT_NE(none.err.find("no target motions"), std::string::npos) << none.err;
}

TEST(CliOptions, OtherCommandsNumbersAndMissingValues) {
    expect_usage_error({"bench-train", "--hidden", "abc", "--no-peer"}, "--hidden entry is 'abc'");
    expect_usage_error({"bench-train", "--hidden", "8", "--iters", "-1", "--no-peer"}, "--iters is '-1'");  // ran -1 iterations
    expect_usage_error({"bench-train", "--hidden", "8", "--batch", "0", "--no-peer"}, "--batch is '0'");
    expect_usage_error({"eval", "--model", "m.safetensors", "--data", "d", "--smoothing"}, "--smoothing: expected a value after it");
    expect_usage_error({"eval", "--model", "m.safetensors", "--data", "d", "--smoothing", "2"},
                       "--smoothing is '2', expected a number from 0 to 1");
    expect_usage_error({"view", "--recording", "r.csv", "--out", "s.svg", "--frames"}, "--frames: expected a value after it");
    expect_usage_error({"bvh", "retarget", "x.bvh", "--out"}, "--out: expected a value after it");
}

// record --name became DIR/inputs/NAME.csv as given: "../../x" wrote outside the dataset folder.
TEST(CliOptions, RecordNameMustBeAFileNameInsideTheDataset) {
    const std::string dir = ts::make_temp_dir("cli-record");
    expect_usage_error({"record", "--dataset", dir + "/ds", "--input", dir + "/r.csv", "--target", dir + "/t.bvh",
                        "--operator", "P1", "--label", "squat", "--name", "../../escaped"},
                       "--name is '../../escaped', expected a file name of A-Z a-z 0-9 _ - .");
    expect_usage_error({"record", "--dataset", dir + "/ds", "--input", dir + "/my rec.csv", "--target", dir + "/t.bvh",
                        "--operator", "P1", "--label", "squat"},
                       "--name is 'my rec'");
    EXPECT_FALSE(std::filesystem::exists(dir + "/ds"));
}

// bvh retarget wrote a 0-frame avatar BVH when --drop-first took every frame.
TEST(CliOptions, RetargetRefusesToWriteNoFrames) {
    const std::string bvh = INTENTBODY_SHARED_DIR "/data/mocap/hdm05_amc2bvh/bd/HDM_bd_squat1Reps_001_120.bvh";
    if (!std::filesystem::exists(bvh)) GTEST_SKIP() << bvh << " not present";
    const std::string dir = ts::make_temp_dir("cli-bvh");
    const auto ok = run_cli({"bvh", "retarget", bvh, "--out", dir + "/ok.bvh"});
    ASSERT_EQ(ok.exit_code, 0) << ok.err;  // the asf rig is detected
    const auto r = run_cli({"bvh", "retarget", bvh, "--out", dir + "/out.bvh", "--drop-first", "100000"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("no frames to write (140 in the file, --drop-first 100000)"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.bvh"));
}

TEST(CliOptions, EveryCommandAnswersHelpWithItsUsageAndRunsNothing) {
    for (const std::string cmd : {"bench-train", "bvh", "calibrate", "eval", "record", "synth", "train", "version", "view"}) {
        const auto r = run_cli({cmd, "--help"});
        EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
        EXPECT_EQ(r.out.rfind("usage: intentbody " + cmd, 0), 0u) << cmd << "\n" << r.out;
        EXPECT_EQ(r.out.find("intentbody f/s"), std::string::npos) << cmd << ": the benchmark ran\n" << r.out;
    }
    const auto list = run_cli({"help"});
    EXPECT_EQ(list.exit_code, 0);
    EXPECT_NE(list.out.find("  bench-train  training throughput"), std::string::npos) << list.out;
    EXPECT_NE(list.out.find("  view         draw frames"), std::string::npos) << list.out;
    const auto missing = run_cli({"eval"});  // a usage error prints the same text to stderr
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_EQ(missing.err.rfind("usage: intentbody eval", 0), 0u) << missing.err;
}
