#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "motion/dataset.h"
#include "motion/synth_dataset.h"

using namespace intentbody;
namespace fs = std::filesystem;

namespace {

// One folder per test: ctest runs the tests of this file in parallel processes.
fs::path fresh_dir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path d = fs::path(INTENTBODY_BINARY_DIR) / "test_data" /
                       (std::string(info->test_suite_name()) + "." + info->name()) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void write_file(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

// Writes dataset.json with `json` into a folder holding one valid clip (inputs/a.csv, targets/a.bvh).
fs::path dataset_with_index(const std::string& name, const std::string& json) {
    const fs::path d = fresh_dir(name);
    BuiltinDatasetOptions o;
    o.operators = {"C1"};
    auto clips = make_builtin_dataset(o);
    clips.resize(1);
    clips[0].name = "a";
    write_dataset(d.string(), clips);
    write_file(d / "dataset.json", json);
    return d;
}

void expect_load_error(const std::string& json, const std::string& why) {
    const fs::path d = dataset_with_index("bad", json);
    try {
        load_dataset(d.string());
        FAIL() << "no error, expected " << why;
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("dataset.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
}

const char* kEntry = R"("input": "inputs/a.csv", "target": "targets/a.bvh", "operator": "C1", "label": "squat")";

}  // namespace

TEST(Dataset, BuiltinHasEveryOperatorAndClassAndSplitsByGroup) {
    const auto clips = make_builtin_dataset({});
    EXPECT_EQ(clips.size(), 9u * 11u);
    const DatasetSplit s = split_by_group(clips);
    EXPECT_EQ(s.creator.size(), 3u * 11u);
    EXPECT_EQ(s.heldout.size(), 6u * 11u);
    for (const auto& c : clips) {
        EXPECT_FALSE(c.input.samples.empty());
        EXPECT_GT(c.target.num_frames(), 30);
        EXPECT_NEAR(c.input.samples.back().t, c.target.duration(), 0.05);
    }
}

TEST(Dataset, WriteThenLoadRoundTrips) {
    const fs::path d = fresh_dir("roundtrip");
    BuiltinDatasetOptions o;
    o.operators = {"C2", "H3"};
    o.mode = "direct";
    const auto clips = make_builtin_dataset(o);
    write_dataset(d.string(), clips);
    const auto back = load_dataset(d.string());
    ASSERT_EQ(back.size(), clips.size());
    for (size_t i = 0; i < clips.size(); ++i) {
        EXPECT_EQ(back[i].name, clips[i].name);
        EXPECT_EQ(back[i].operator_id, clips[i].operator_id);
        EXPECT_EQ(back[i].label, clips[i].label);
        EXPECT_EQ(back[i].group, clips[i].group);
        EXPECT_EQ(back[i].mode, "direct");
        ASSERT_EQ(back[i].input.samples.size(), clips[i].input.samples.size());
        EXPECT_LT((back[i].input.samples[5].left.position - clips[i].input.samples[5].left.position).norm(), 1e-5f);
        ASSERT_EQ(back[i].target.num_frames(), clips[i].target.num_frames());
        EXPECT_LT((back[i].target.root.back() - clips[i].target.root.back()).norm(), 1e-5f);
    }
}

TEST(Dataset, GroupDefaultsFromTheOperatorId) {
    const fs::path d = dataset_with_index("groups", std::string("{\"clips\": [{") + R"("input": "inputs/a.csv", "target": "targets/a.bvh", "operator": "H5", "label": "squat")" + "}]}");
    const auto c = load_dataset(d.string());
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].group, "heldout");
    EXPECT_EQ(c[0].name, "a");
}

TEST(DatasetErrors, MissingClips) { expect_load_error("{}", "\"clips\" array"); }
TEST(DatasetErrors, ClipsNotAnArray) { expect_load_error("{\"clips\": 3}", "\"clips\" must be an array"); }
TEST(DatasetErrors, ClipNotAnObject) { expect_load_error("{\"clips\": [3]}", "clips[0]: expected an object"); }
TEST(DatasetErrors, MissingInput) {
    expect_load_error(R"({"clips": [{"target": "targets/a.bvh", "operator": "C1", "label": "squat"}]})", "clips[0].input: missing");
}
TEST(DatasetErrors, MissingOperator) {
    expect_load_error(R"({"clips": [{"input": "inputs/a.csv", "target": "targets/a.bvh", "label": "squat"}]})", "clips[0].operator: missing");
}
TEST(DatasetErrors, WrongType) {
    expect_load_error(R"({"clips": [{"input": "inputs/a.csv", "target": "targets/a.bvh", "operator": 7, "label": "squat"}]})",
                      "clips[0].operator: expected a string, found number");
}
TEST(DatasetErrors, BadGroup) {
    expect_load_error(std::string("{\"clips\": [{") + kEntry + ", \"group\": \"vip\"}]}", "clips[0].group: 'vip'");
}
TEST(DatasetErrors, RepeatedName) {
    expect_load_error(std::string("{\"clips\": [{") + kEntry + "}, {" + kEntry + "}]}", "clips[1].name: 'a' repeats");
}
TEST(DatasetErrors, MissingInputFile) {
    expect_load_error(R"({"clips": [{"input": "inputs/nope.csv", "target": "targets/a.bvh", "operator": "C1", "label": "squat"}]})",
                      "clips[0] 'nope'.input: ");
}
TEST(DatasetErrors, MissingTargetFile) {
    expect_load_error(R"({"clips": [{"input": "inputs/a.csv", "target": "targets/nope.bvh", "operator": "C1", "label": "squat"}]})",
                      "targets/nope.bvh: cannot open");
}
TEST(DatasetErrors, MalformedTargetNamesTheLine) {
    const fs::path d = dataset_with_index("badbvh", std::string("{\"clips\": [{") + kEntry + "}]}");
    write_file(d / "targets" / "a.bvh", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Qposition\n}\nMOTION\nFrames: 0\nFrame Time: 0.03\n");
    try {
        load_dataset(d.string());
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("a.bvh:5: unknown channel name 'Qposition'"), std::string::npos) << e.what();
    }
}
TEST(DatasetErrors, MissingDatasetJson) {
    const fs::path d = fresh_dir("empty");
    EXPECT_THROW(load_dataset(d.string()), std::runtime_error);
}

// synth --in-place keeps motions done on the spot (squats, steps within the radius) and leaves out
// those that walk away or go down to the floor.
TEST(Dataset, InPlaceKeepsOnTheSpotMotions) {
    const MotionClip squat = generate_motion(MotionClass::kSquat, {});
    EXPECT_TRUE(is_in_place(squat, 0.5));
    const MotionClip step = generate_motion(MotionClass::kStepLeft, {});
    EXPECT_TRUE(is_in_place(step, 0.5));
    EXPECT_FALSE(is_in_place(step, 0.05));  // the step moves the hips more than 5 cm
    MotionClip walk = squat;
    for (int f = 0; f < walk.num_frames(); ++f) walk.root[size_t(f)].z() -= 0.02f * float(f);  // 2 cm a frame
    EXPECT_FALSE(is_in_place(walk, 0.5));
    MotionClip lying = squat;
    lying.root.back().y() = 0.15f;  // the hips on the floor at the end
    EXPECT_FALSE(is_in_place(lying, 0.5));
}
