// End to end on a tiny model: train on a toy direct-mode dataset, evaluate through the streaming
// estimator, beat the mean-pose baseline clearly; checkpoints resume; config errors are precise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "evaluation/eval.h"
#include "estimator/features.h"
#include "estimator/model_file.h"
#include "motion/motion_library.h"
#include "training/train_clips.h"
#include "training/train_lstm.h"
#include "training/train_model.h"
#include "training/random_model.h"
#include "support/toy_dataset.h"

namespace intentbody {
namespace {

TrainConfig tiny_config() {
    TrainConfig c;
    c.hidden = 32;
    c.batch = 8;
    c.steps = 32;
    c.pose_iterations = 250;
    c.root_iterations = 120;
    c.learning_rate = 1e-2f;
    c.final_learning_rate = 1e-3f;
    c.validate_every = 60;
    c.mode = "standing-direct";
    return c;
}

TEST(TrainEval, TinyModelBeatsTheMeanPoseOnUnseenClips) {
    const auto train = toy::dataset(4, 11, "A", "creator");
    const auto test = toy::dataset(2, 99, "B", "heldout");
    const TrainResult r = train_model(train, tiny_config(), "", "{\"command\":\"test\"}");
    EXPECT_GT(r.training_clips, 8);
    EXPECT_GT(r.validation_clips, 0);
    EvalOptions raw;  // what the networks learned: no output smoothing (its lag), no fitting of the
    raw.estimator.smoothing = 0.f;  // hands to the controllers (it would give the baseline the same hands)
    raw.estimator.hands_follow_controllers = false;
    raw.estimator.still_feet = false;  // nor the feet kept where they stand
    raw.estimator.still_body = 0.f;    // nor a still user's legs from the IK peer
    const EvalReport model = evaluate(r.model, test, raw);
    const EvalReport base = evaluate(mean_pose_model(r.model), test, raw);
    std::printf("toy held-out MPJPE: model %.2f cm, mean pose %.2f cm; MPJRE %.2f vs %.2f deg\n", model.overall.mpjpe_cm,
                base.overall.mpjpe_cm, model.overall.mpjre_deg, base.overall.mpjre_deg);
    EXPECT_LT(model.overall.mpjpe_cm, 0.3 * base.overall.mpjpe_cm);
    EXPECT_LT(model.overall.mpjre_deg, 0.3 * base.overall.mpjre_deg);
    EXPECT_EQ(model.by_label.size(), 3u);
    EXPECT_EQ(model.by_group.count("heldout"), 1u);
    EXPECT_EQ(model.overall.clips, 6);

    // The body-part split covers the 25 joints: 14 upper (Spine to the hands), 11 lower (Hips, legs).
    EXPECT_NEAR(model.overall.mpjpe_cm, (14 * model.overall.upper_body_cm + 11 * model.overall.lower_body_cm) / 25,
                1e-6 * model.overall.mpjpe_cm);
    EXPECT_GT(model.overall.lower_body_cm, 0.0);

    const auto j = nlohmann::json::parse(report_json(model));
    for (const char* k : {"mpjpe_cm", "mpjre_deg", "jitter", "groups", "per_clip", "upper_body_cm", "lower_body_cm"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["per_clip"].size(), 6u);
    EXPECT_NE(report_table(model).find("squat"), std::string::npos);

    // The trained model survives the model file, provenance included.
    const std::string path = std::string(INTENTBODY_BINARY_DIR) + "/eval_tiny_model.safetensors";
    save_model(path, r.model);
    const Model back = load_model(path);
    const auto prov = nlohmann::json::parse(back.meta.provenance_json);
    EXPECT_EQ(prov["command"], "test");
    EXPECT_EQ(prov["config"]["hidden"], 32);
    EXPECT_NEAR(evaluate(back, test, raw).overall.mpjpe_cm, model.overall.mpjpe_cm, 1e-3);
    std::filesystem::remove(path);
}

TEST(TrainEval, InputNoiseIsDeterministicAndChangesTraining) {
    const auto train = toy::dataset(2, 11, "A", "creator");
    TrainConfig c = tiny_config();
    c.pose_iterations = 20;
    c.root_iterations = 0;
    const Model plain = train_model(train, c, "", "{}").model;
    c.input_noise = 0.3f;
    const Model a = train_model(train, c, "", "{}").model;
    const Model b = train_model(train, c, "", "{}").model;
    EXPECT_EQ(a.pose.fc.weight, b.pose.fc.weight);  // same seed, same noise
    EXPECT_GT((a.pose.fc.weight - plain.pose.fc.weight).norm(), 1e-4f);
}

TEST(TrainEval, FineTuningStartsFromTheGivenModel) {
    const auto first = toy::dataset(4, 11, "A", "creator");
    const auto second = toy::dataset(2, 12, "B", "creator");
    const auto test = toy::dataset(2, 99, "C", "heldout");
    const Model base = train_model(first, tiny_config(), "", "{}").model;

    EvalOptions raw;
    raw.estimator.smoothing = 0.f;
    raw.estimator.hands_follow_controllers = false;
    raw.estimator.still_feet = false;
    raw.estimator.storage = WeightStorage::kFloat32;  // int8 rounds each weight row by its own scale

    // No iterations: the start model's function comes back, its normalisation taken from the new
    // data as a fresh start's is (the weights change to match).
    TrainConfig none = tiny_config();
    none.pose_iterations = none.root_iterations = 0;
    const Model same = train_model(second, none, "", "{}", {}, &base).model;
    const Model fresh_none = train_model(second, none, "", "{}").model;
    EXPECT_EQ(same.pose.in_mean, fresh_none.pose.in_mean);
    EXPECT_EQ(same.root.out_std, fresh_none.root.out_std);
    EXPECT_NE(same.pose.in_mean, base.pose.in_mean);
    const EvalReport base_report = evaluate(base, test, raw), same_report = evaluate(same, test, raw);
    EXPECT_NEAR(same_report.overall.mpjpe_cm, base_report.overall.mpjpe_cm, 1e-3);
    EXPECT_NEAR(same_report.overall.mpjpe_root_relative_cm, base_report.overall.mpjpe_root_relative_cm, 1e-3);

    // A few iterations from the start model end far better than as many from scratch.
    TrainConfig few = tiny_config();
    few.pose_iterations = 20;
    few.root_iterations = 10;
    few.learning_rate = 2e-3f;
    const Model tuned = train_model(second, few, "", "{}", {}, &base).model;
    const Model fresh = train_model(second, few, "", "{}").model;
    EXPECT_GT((tuned.pose.fc.weight - base.pose.fc.weight).norm(), 1e-5f);
    const double tuned_cm = evaluate(tuned, test, raw).overall.mpjpe_cm, fresh_cm = evaluate(fresh, test, raw).overall.mpjpe_cm;
    std::printf("20 iterations: from the start model %.2f cm, from scratch %.2f cm\n", tuned_cm, fresh_cm);
    EXPECT_LT(tuned_cm, 0.5 * fresh_cm);

    // A start model of another shape or kind is refused, naming the field.
    TrainConfig wider = tiny_config();
    wider.hidden = 16;
    try {
        train_model(second, wider, "", "{}", {}, &base);
        ADD_FAILURE() << "a start model of another hidden size was used";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("start model: hidden: the config has 16, the model 32"), std::string::npos) << e.what();
    }
    TrainConfig six_d = tiny_config();
    six_d.rotation = RotationRep::kSixD;
    EXPECT_THROW(train_model(second, six_d, "", "{}", {}, &base), std::invalid_argument);
}

TEST(TrainEval, CheckpointResumesAndRefusesAnotherConfig) {
    const auto train = toy::dataset(2, 12, "A", "creator");
    TrainConfig cfg = tiny_config();
    cfg.pose_iterations = 60;
    cfg.root_iterations = 30;
    cfg.validate_every = 30;
    const std::string ckpt = std::string(INTENTBODY_BINARY_DIR) + "/eval_test.ckpt";
    std::filesystem::remove(ckpt);
    const TrainResult a = train_model(train, cfg, ckpt, "{}");
    ASSERT_TRUE(std::filesystem::exists(ckpt));
    // A finished checkpoint: the second run trains nothing and returns the same networks.
    int reports = 0;
    const TrainResult b = train_model(train, cfg, ckpt, "{}", [&](const TrainProgress&) { ++reports; });
    EXPECT_EQ(reports, 0);
    EXPECT_EQ(a.model.pose.fc.weight, b.model.pose.fc.weight);
    EXPECT_EQ(a.model.root.lstm[0].w_hh, b.model.root.lstm[0].w_hh);
    {  // a NaN in the checkpoint (its last float) is refused, not resumed into a model of NaNs
        std::fstream f(ckpt, std::ios::binary | std::ios::in | std::ios::out);
        f.seekp(-4, std::ios::end);
        const float nan = std::nanf("");
        f.write(reinterpret_cast<const char*>(&nan), 4);
    }
    try {
        train_model(train, cfg, ckpt, "{}");
        ADD_FAILURE() << "a checkpoint with a NaN was resumed";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("non-finite values"), std::string::npos) << e.what();
    }
    cfg.hidden = 16;
    EXPECT_THROW(train_model(train, cfg, ckpt, "{}"), std::runtime_error);
    std::filesystem::remove(ckpt);
}

TEST(TrainEval, ConfigErrorsNameTheField) {
    const TrainConfig c = TrainConfig::from_json(R"({"hidden": 64, "rotation": "6d", "groups": []})", "x.json");
    EXPECT_EQ(c.hidden, 64);
    EXPECT_EQ(c.rotation, RotationRep::kSixD);
    EXPECT_TRUE(c.groups.empty());
    EXPECT_EQ(TrainConfig::from_json(c.to_json(), "y").to_json(), c.to_json());
    auto message = [](const std::string& text) {
        try {
            TrainConfig::from_json(text, "cfg.json");
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(R"({"hiden": 3})"), "cfg.json: hiden: expected a known field (hidden, layers, rotation, ...; docs/training.md), found an unknown field");
    EXPECT_NE(message(R"({"hidden": 0})").find("cfg.json: hidden: expected an integer >= 1, found 0"), std::string::npos);
    EXPECT_NE(message(R"({"rotation": "euler"})").find("rotation: expected \"axis_angle\" or \"6d\""), std::string::npos);
    EXPECT_NE(message("{").find("cfg.json: not valid JSON"), std::string::npos);
    // Sizes that cannot be allocated are refused by name (they gave std::bad_alloc, and 3e9 wrapped to a
    // negative hidden size).
    EXPECT_NE(message(R"({"hidden": 3000000000})").find("cfg.json: hidden: expected an integer <= 4096, found 3000000000"),
              std::string::npos);
    EXPECT_NE(message(R"({"hidden": 100000000})").find("cfg.json: hidden: expected an integer <= 4096"), std::string::npos);
    EXPECT_NE(message(R"({"layers": 1000000})").find("cfg.json: layers: expected an integer <= 16"), std::string::npos);
    EXPECT_NE(message(R"({"threads": 100000})").find("cfg.json: threads: expected an integer <= 256"), std::string::npos);
    EXPECT_NE(message(R"({"hidden": -5})").find("cfg.json: hidden: expected an integer >= 1, found -5"), std::string::npos);
    EXPECT_NE(message(R"({"batch": 4096, "steps": 4096})").find("cfg.json: batch, steps, hidden, layers: expected 4 x hidden"),
              std::string::npos);
    EXPECT_EQ(message(R"({"hidden": 1000, "batch": 32, "steps": 64})"), "no error");  // the published size
}

// A number beyond double's range made nlohmann::json throw out_of_range, which escaped from_json
// instead of its documented std::invalid_argument (found by fuzz_train_config).
TEST(TrainEval, ConfigWithANumberOutOfDoubleRangeIsInvalidJson) {
    try {
        TrainConfig::from_json(R"({"learning_rate": 21e400})", "cfg.json");
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("cfg.json: not valid JSON"), std::string::npos) << e.what();
    }
}

// builtin:MODE:N:SEED took "1x" as 1 and "-1" as seed 4294967295.
TEST(TrainClips, BuiltinSpecNumbersAreWholeAndInRange) {
    auto message = [](const std::string& spec) {
        try {
            load_clips(spec);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    for (const char* bad : {"builtin:seated:1x", "builtin:seated:1:-1", "builtin:seated:0", "builtin:seated:100000",
                            "builtin:seated:1:2:C1:4", "builtin:seated:"})
        EXPECT_NE(message(bad).find(std::string("--data ") + bad + ": expected builtin:MODE[:CLIPS_PER_CLASS[:SEED[:OPERATORS]]]"),
                  std::string::npos) << bad << ": " << message(bad);
}

// The fourth part names the operators: a group or ids (operator_sim.h operators_named).
TEST(TrainClips, BuiltinSpecNamesItsOperators) {
    const auto wide = load_clips("builtin:seated:1:1:wide");
    ASSERT_EQ(wide.size(), 6u * paper_motion_classes().size());
    for (const auto& c : wide) {
        EXPECT_EQ(c.operator_id[0], 'W');
        EXPECT_EQ(c.group, "heldout");
    }
    const auto two = load_clips("builtin:seated:1:1:C1,S2");
    ASSERT_EQ(two.size(), 2u * paper_motion_classes().size());
    EXPECT_EQ(two.front().operator_id, "C1");
    EXPECT_EQ(two.back().operator_id, "S2");
    try {
        load_clips("builtin:seated:1:1:nobody");
        ADD_FAILURE() << "an unknown operator was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("--data builtin:seated:1:1:nobody: unknown operator 'nobody'"), std::string::npos)
            << e.what();
    }
}

// An empty dataset trained and evaluated nothing and said so only by a table of zeros.
TEST(TrainClips, EmptyDatasetIsAnError) {
    const auto dir = std::filesystem::temp_directory_path() / "ib_empty_dataset";
    std::filesystem::create_directories(dir);
    { std::FILE* f = std::fopen((dir / "dataset.json").c_str(), "wb"); std::fputs("{\"clips\": []}", f); std::fclose(f); }
    try {
        load_clips(dir.string());
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("dataset.json: clips: expected at least one clip, found none"), std::string::npos) << e.what();
    }
}

// push() hands on only the newest of the frames one late sample catches up on; the evaluation
// scored only those, so a hitch in the input (or an app rate under the model's) left frames out
// and the velocity and jitter metrics took two frames apart for one.
TEST(Eval, EveryProducedFrameIsScored) {
    DatasetClip clip = toy::dataset(1, 5, "A", "creator")[0];
    std::vector<TrackingSample> kept;
    for (const TrackingSample& s : clip.input.samples)
        if (s.t < 1.0 || s.t >= 1.5) kept.push_back(s);  // a 0.5 s hitch: 15 frames in one push
    clip.input.samples = kept;
    const Model m = random_model(16, 1);
    std::vector<double> times;
    features_for_recording(m.meta, clip.input.samples, &times);
    const ClipEval e = evaluate_clip(m, clip);
    EXPECT_EQ(e.metrics.frames, (long long)times.size());
}

}  // namespace
}  // namespace intentbody
