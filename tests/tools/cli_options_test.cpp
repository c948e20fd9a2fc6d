// The `intentbody` command's option parsing, run as a child process: a missing or malformed value
// or an unknown option is a usage error (exit 2) naming the option and what it takes (or the
// closest known one), never std::stoi's "stoi", a crash or a silent fallback; the defaults --help
// shows are the ones used.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>

#include "estimator/estimator.h"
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

// The default `intentbody CMD --help` shows for `option` ("" when it shows none): the text after
// "default " in the option's entry (its line and the indented lines under it).
std::string help_default(const std::vector<std::string>& cmd, const std::string& option) {
    std::vector<std::string> args = cmd;
    args.push_back("--help");
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const size_t at = r.out.find("\n  " + option + " ");
    if (at == std::string::npos) {
        ADD_FAILURE() << option << " not in the help of " << cmd[0] << ":\n" << r.out;
        return "";
    }
    size_t end = r.out.find('\n', at + 1);
    while (end != std::string::npos && r.out.compare(end, 5, "\n    ") == 0) end = r.out.find('\n', end + 1);
    const std::string entry = r.out.substr(at + 1, end - at - 1);
    std::smatch m;
    return std::regex_search(entry, m, std::regex("[(;] ?default ([^;)]+)\\)")) ? m[1].str() : "";
}

}  // namespace

// A misspelt option ran with the default (`eval --smoothingg 0` evaluated smoothing 0.5, exit 0).
TEST(CliOptions, UnknownOptionIsRefusedNamingTheClosestKnownOne) {
    const std::string dir = ts::make_temp_dir("cli-unknown");
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"eval", "--model", "m.safetensors", "--data", "d", "--smoothingg", "0"},
         "intentbody eval: unknown option --smoothingg (did you mean --smoothing?)"},
        {{"eval", "--model", "m.safetensors", "--data", "d", "--smoothingg=0"},
         "intentbody eval: unknown option --smoothingg (did you mean --smoothing?)"},
        {{"eval", "--model", "m.safetensors", "--data", "d", "--no-hand-kit"},
         "intentbody eval: unknown option --no-hand-kit (did you mean --no-hand-ik?)"},
        {{"synth", "--out", dir + "/ds", "--mocap", "none", "--buildin", "1"},
         "intentbody synth: unknown option --buildin (did you mean --builtin?)"},
        {{"synth", "--out", dir + "/ds", "--mocap", "none", "--arm-swap", "1"},
         "intentbody synth: unknown option --arm-swap (did you mean --arm-swaps?)"},
        {{"view", "--recording", "r.csv", "--out", dir + "/s.svg", "--framess", "3"},
         "intentbody view: unknown option --framess (did you mean --frames?)"},
        {{"train", "--data", "d", "--out", dir + "/m.safetensors", "--no-checkpiont"},
         "intentbody train: unknown option --no-checkpiont (did you mean --no-checkpoint?)"},
        {{"bench-train", "--hidden", "8", "--no-peer", "--thread", "1"},
         "intentbody bench-train: unknown option --thread (did you mean --threads?)"},
        {{"calibrate", "--recording", "r.csv", "--jsno"}, "intentbody calibrate: unknown option --jsno (did you mean --json?)"},
        {{"record", "--dataset", dir + "/ds", "--input", "r.csv", "--target", "t.bvh", "--operator", "P1", "--label", "squat",
          "-group", "creator"},
         "intentbody record: unknown option -group (did you mean --group?)"},
        {{"bvh", "retarget", "x.bvh", "--out", dir + "/o.bvh", "--unit", "0.01"},
         "intentbody bvh: unknown option --unit (did you mean --units?)"},
        {{"bvh", "info", "x.bvh", "--out", dir + "/o.bvh"}, "intentbody bvh: unknown option --out (bvh info takes no options)"},
        {{"version", "--verbose"}, "intentbody version: unknown option --verbose (version takes no options)"},
        {{"train", "--data", "d", "--out", dir + "/m.safetensors", "--xyzzy"},
         "intentbody train: unknown option --xyzzy (known: --data, --out, --config, --start, --checkpoint, --no-checkpoint, --quiet)"},
    };
    for (const auto& c : cases) {
        const auto r = run_cli(c.args);
        EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.err;
        EXPECT_EQ(r.err, c.message + "\n") << c.args[0];  // the message alone: no usage text, nothing ran
        EXPECT_EQ(r.out, "") << c.args[0];
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/ds"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/m.safetensors"));
    expect_usage_error({"bvh", "retarget", "x.bvh", "--out", dir + "/o.bvh", "--drop-firts", "1"},
                       "unknown option --drop-firts (did you mean --drop-first?)");
    expect_usage_error({"bvh", "retargte", "x.bvh"}, "unknown subcommand 'retargte' (did you mean retarget?)");
}

// Words and repeats that were ignored: an extra argument, an option given twice (the first one
// won), a value given to a flag.
TEST(CliOptions, ExtraWordsRepeatsAndFlagValuesAreRefused) {
    const std::vector<std::string> eval = {"eval", "--model", "m.safetensors", "--data", "d"};
    auto with = [&](std::initializer_list<std::string> extra) {
        std::vector<std::string> a = eval;
        a.insert(a.end(), extra);
        return a;
    };
    expect_usage_error(with({"extra"}), "unexpected argument 'extra'");
    expect_usage_error(with({"--smoothing", "0", "--smoothing", "1"}), "--smoothing is given twice");
    expect_usage_error(with({"--json=yes"}), "--json takes no value");
    expect_usage_error(with({"--smoothing="}), "--smoothing: expected a value after it");
    expect_usage_error({"adapt", "--model", "m.safetensors", "--data", "d", "--out", "a.safetensors", "--fit", "all"},
                       "--fit: expected inputs, readouts or both, found 'all'");
    expect_usage_error({"bvh", "info"}, "expected FILE.bvh");
    expect_usage_error({"bvh", "info", "a.bvh", "b.bvh"}, "unexpected argument 'b.bvh'");
    const auto missing = run_cli({"eval", "--data", "d"});  // the usage, then what is missing
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_EQ(missing.err.rfind("usage: intentbody eval", 0), 0u) << missing.err;
    EXPECT_NE(missing.err.find("intentbody eval: expected --model MODEL.safetensors\n"), std::string::npos) << missing.err;
}

// Each default is declared once, in the command's option table: --help shows the value the
// command then runs with (the usage text and the parsing call each had their own copy).
TEST(CliOptions, DefaultShownInHelpIsTheOneUsed) {
    const std::string builtin = help_default({"synth"}, "--builtin"), fps = help_default({"synth"}, "--fps");
    ASSERT_FALSE(builtin.empty());
    ASSERT_FALSE(fps.empty());
    const std::string ds = ts::make_temp_dir("cli-defaults") + "/ds";
    const auto synth = run_cli({"synth", "--out", ds, "--mocap", "none", "--operators", "C1", "--mode", "direct"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    EXPECT_NE(synth.out.find("(11 classes x " + builtin + ")"), std::string::npos) << builtin << "\n" << synth.out;
    const std::string target = ds + "/targets/builtin_squat_0.bvh";
    const std::string bvh = ts::read_text(target);
    char frame_time[32];
    std::snprintf(frame_time, sizeof frame_time, "Frame Time: %.8g\n", 1.0 / std::stod(fps));  // as write_bvh writes it
    EXPECT_NE(bvh.find(frame_time), std::string::npos) << "--fps default " << fps;

    const std::string frames = help_default({"view"}, "--frames");
    ASSERT_FALSE(frames.empty());
    const auto view = run_cli({"view", "--bvh", target, "--out", ds + "/sheet.svg"});
    ASSERT_EQ(view.exit_code, 0) << view.err;
    EXPECT_NE(view.out.find("sheet.svg: " + frames + " frames of"), std::string::npos) << frames << "\n" << view.out;

    // eval's post-processing defaults are the layer's (EstimatorOptions), shown and used.
    const std::string smoothing = help_default({"eval"}, "--smoothing"), follow = help_default({"eval"}, "--head-follow");
    const intentbody::EstimatorOptions layer;
    ASSERT_FALSE(smoothing.empty());
    ASSERT_FALSE(follow.empty());
    EXPECT_EQ(smoothing, "auto");  // the mode's own, as the layer's
    EXPECT_EQ(layer.smoothing, intentbody::kModeSmoothing);
    EXPECT_EQ(float(std::stod(follow)), layer.head_follow_s);
    const auto eval = run_cli({"eval", "--model", INTENTBODY_SOURCE_DIR "/models/standing-direct.safetensors", "--data", ds});
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    char used[96];
    std::snprintf(used, sizeof used, "smoothing auto (%.2f seated, %.2f standing), head follow %.2f s\n",
                  intentbody::kSeatedSmoothing, intentbody::kStandingSmoothing, std::stod(follow));
    EXPECT_NE(eval.out.find(used), std::string::npos) << used << "\n" << eval.out;
    const auto fixed = run_cli({"eval", "--model", INTENTBODY_SOURCE_DIR "/models/standing-direct.safetensors", "--data", ds,
                                "--smoothing", "0.25"});
    ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
    EXPECT_NE(fixed.out.find("smoothing 0.25, head follow"), std::string::npos) << fixed.out;

    EXPECT_EQ(help_default({"bvh"}, "--units"), "0.01");  // bvh retarget's, under its subcommand
    EXPECT_EQ(help_default({"synth"}, "--latency-ms"), "");  // no one default: each operator its own
}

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
    for (const std::string cmd : {"adapt", "bench-train", "bvh", "calibrate", "eval", "record", "synth", "train", "version", "view"}) {
        const auto r = run_cli({cmd, "--help"});
        EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
        EXPECT_EQ(r.out.rfind("usage: intentbody " + cmd, 0), 0u) << cmd << "\n" << r.out;
        EXPECT_EQ(r.out.find("intentbody f/s"), std::string::npos) << cmd << ": the benchmark ran\n" << r.out;
    }
    const auto list = run_cli({"help"});
    EXPECT_EQ(list.exit_code, 0);
    EXPECT_NE(list.out.find("  bench-train  training throughput"), std::string::npos) << list.out;
    EXPECT_NE(list.out.find("  view         show a motion"), std::string::npos) << list.out;
    const auto missing = run_cli({"eval"});  // a usage error prints the same text to stderr
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_EQ(missing.err.rfind("usage: intentbody eval", 0), 0u) << missing.err;
}
