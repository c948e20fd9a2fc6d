// Layer config parsing: good files, bad keys and types (named in the message, defaults kept),
// relative paths, environment overrides.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <tuple>

#include "layer/config.h"
#include "support/process.h"

using intentbody::layer::Config;
using intentbody::layer::LogLevel;
using intentbody::layer::parse_config;
using intentbody::EstimatorOptions;
using intentbody::kModeSmoothing;
using intentbody::kSeatedSmoothing;
using intentbody::kStandingSmoothing;
using intentbody::smoothing_for;

namespace {

bool any_contains(const std::vector<std::string>& v, const std::string& s) {
    for (const auto& m : v)
        if (m.find(s) != std::string::npos) return true;
    return false;
}

TEST(LayerConfig, GoodFileIsReadCompletely) {
    std::vector<std::string> msgs;
    const Config c = parse_config(R"({
        "record": "rec.csv", "log_level": "debug", "log_file": "logs/x.log", "model": "../models/m.safetensors",
        "mode": "standing-direct", "user_height_m": 1.82, "smoothing": 0.25, "weights": "bf16", "foot_lock": false,
        "still_feet": false, "still_body": 0.5, "elbow_from_hand": 0.25, "kernels": "generic", "extensions": ["XR_FB_body_tracking"],
        "override_runtime_body_tracking": true, "_comment": "ok"})",
                                  "cfg.json", "/etc/ib", &msgs);
    EXPECT_TRUE(msgs.empty()) << msgs.front();
    EXPECT_EQ(c.record, "/etc/ib/rec.csv");
    EXPECT_EQ(c.log_level, LogLevel::Debug);
    EXPECT_EQ(c.log_file, "/etc/ib/logs/x.log");  // relative, like record: against the config's folder
    EXPECT_EQ(c.model, "/etc/models/m.safetensors");
    EXPECT_FALSE(c.estimator.seated);
    EXPECT_FLOAT_EQ(c.estimator.user_height_m, 1.82f);
    EXPECT_FALSE(c.estimator.auto_height);  // a height given is kept
    EXPECT_TRUE(Config{}.estimator.auto_height);  // by default measured from the headset, from 1.70 m
    EXPECT_FLOAT_EQ(Config{}.estimator.user_height_m, 1.70f);
    std::vector<std::string> auto_msgs;
    const Config a = parse_config(R"({"user_height_m": "auto"})", "auto.json", "/", &auto_msgs);
    EXPECT_TRUE(auto_msgs.empty());
    EXPECT_TRUE(a.estimator.auto_height);
    EXPECT_FLOAT_EQ(c.estimator.smoothing, 0.25f);
    EXPECT_EQ(c.estimator.storage, intentbody::WeightStorage::kBFloat16);
    EXPECT_EQ(Config{}.estimator.storage, intentbody::WeightStorage::kInt8);
    EXPECT_FALSE(c.estimator.foot_lock);
    EXPECT_FALSE(c.estimator.still_feet);
    EXPECT_TRUE(Config{}.estimator.still_feet);
    EXPECT_EQ(c.estimator.kernels, intentbody::KernelLevel::kGeneric);
    EXPECT_FLOAT_EQ(c.estimator.still_body, 0.5f);
    EXPECT_FLOAT_EQ(Config{}.estimator.still_body, 1.f);
    EXPECT_FLOAT_EQ(c.estimator.elbow_from_hand, 0.25f);
    EXPECT_FLOAT_EQ(Config{}.estimator.elbow_from_hand, 1.f);
    EXPECT_EQ(Config{}.estimator.kernels, intentbody::KernelLevel::kAuto);
    ASSERT_EQ(c.extensions.size(), 1u);
    EXPECT_EQ(c.extensions[0], "XR_FB_body_tracking");
    EXPECT_TRUE(c.override_runtime_body_tracking);
}

TEST(LayerConfig, WrongTypesNameTheKeyAndKeepDefaults) {
    std::vector<std::string> msgs;
    const Config d;
    const Config c = parse_config(R"({"record": 3, "log_level": "loud", "mode": "flying", "user_height_m": "tall",
        "smoothing": 2, "extensions": ["XR_FOO"], "override_runtime_body_tracking": "yes", "model": [],
        "weights": "fp16", "foot_lock": 1, "kernels": "avx1024", "still_body": -0.1,
        "elbow_from_hand": "yes"})",
                                  "bad.json", "/x", &msgs);
    EXPECT_EQ(msgs.size(), 13u);
    EXPECT_TRUE(any_contains(msgs, "bad.json: key \"record\" must be a string (found 3)"));
    EXPECT_TRUE(any_contains(msgs, "key \"log_level\" must be one of the strings"));
    EXPECT_TRUE(any_contains(msgs, "key \"mode\" must be one of the strings \"auto\", \"seated-intent\", \"standing-direct\""));
    EXPECT_TRUE(any_contains(msgs, "key \"user_height_m\" must be a number in [0.5, 3]"));
    EXPECT_TRUE(any_contains(msgs, "key \"smoothing\" must be a number in [0, 1]"));
    EXPECT_TRUE(any_contains(msgs, "key \"extensions\" must be an array of extension names"));
    EXPECT_TRUE(any_contains(msgs, "key \"override_runtime_body_tracking\" must be true or false"));
    EXPECT_TRUE(any_contains(msgs, "key \"model\" must be a string"));
    EXPECT_TRUE(any_contains(msgs, "key \"weights\" must be one of the strings \"fp32\", \"bf16\", \"int8\""));
    EXPECT_TRUE(any_contains(msgs, "key \"foot_lock\" must be true or false"));
    EXPECT_TRUE(any_contains(msgs, "key \"still_body\" must be a number in [0, 1]"));
    EXPECT_TRUE(any_contains(msgs, "key \"elbow_from_hand\" must be a number in [0, 1]"));
    EXPECT_TRUE(any_contains(msgs, "key \"kernels\" must be one of the strings \"auto\", \"generic\", \"avx2\""));
    EXPECT_EQ(c.record, "");
    EXPECT_EQ(c.log_level, d.log_level);
    EXPECT_EQ(c.estimator.seated, d.estimator.seated);
    EXPECT_EQ(c.estimator.user_height_m, d.estimator.user_height_m);
    EXPECT_EQ(c.extensions, d.extensions);
    // Every rejected key keeps its default, including those out of range (smoothing 2) and of the
    // wrong type (foot_lock 1, a number, is not a boolean).
    EXPECT_EQ(c.estimator.smoothing, d.estimator.smoothing);
    EXPECT_EQ(c.estimator.storage, d.estimator.storage);
    EXPECT_EQ(c.estimator.foot_lock, d.estimator.foot_lock);
    EXPECT_EQ(c.estimator.kernels, d.estimator.kernels);
    EXPECT_EQ(c.estimator.still_body, d.estimator.still_body);
    EXPECT_EQ(c.estimator.elbow_from_hand, d.estimator.elbow_from_hand);
    EXPECT_EQ(c.override_runtime_body_tracking, d.override_runtime_body_tracking);
    EXPECT_EQ(c.model, d.model);
}

// "smoothing" is the mode's own unless a number is given (estimator.h smoothing_for).
TEST(LayerConfig, SmoothingIsTheModesOwnUnlessANumberIsGiven) {
    EXPECT_EQ(Config{}.estimator.smoothing, kModeSmoothing);
    std::vector<std::string> msgs;
    const Config a = parse_config(R"({"smoothing": 0.3})", "s.json", "/", &msgs);
    const Config b = parse_config(R"({"smoothing": "auto"})", "s.json", "/", &msgs);
    const Config c = parse_config(R"({"smoothing": "smooth"})", "s.json", "/", &msgs);
    EXPECT_FLOAT_EQ(a.estimator.smoothing, 0.3f);
    EXPECT_EQ(b.estimator.smoothing, kModeSmoothing);
    EXPECT_EQ(c.estimator.smoothing, kModeSmoothing);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("s.json: key \"smoothing\" must be a number in [0, 1] or \"auto\" (found \"smooth\")"), std::string::npos)
        << msgs[0];
    EstimatorOptions seated, standing;
    standing.seated = false;
    EXPECT_FLOAT_EQ(smoothing_for(seated), kSeatedSmoothing);
    EXPECT_FLOAT_EQ(smoothing_for(standing), kStandingSmoothing);
    seated.smoothing = 0.3f;
    EXPECT_FLOAT_EQ(smoothing_for(seated), 0.3f);
}

TEST(LayerConfig, RangeEndsAreAcceptedAndJustOutsideIsNot) {
    for (const auto& [text, height, smoothing] :
         {std::tuple{R"({"user_height_m": 0.5, "smoothing": 0})", 0.5, 0.0},
          std::tuple{R"({"user_height_m": 3, "smoothing": 1})", 3.0, 1.0}}) {
        std::vector<std::string> msgs;
        const Config c = parse_config(text, "ends.json", "/", &msgs);
        EXPECT_TRUE(msgs.empty()) << text << ": " << msgs.front();
        EXPECT_FLOAT_EQ(c.estimator.user_height_m, float(height)) << text;
        EXPECT_FLOAT_EQ(c.estimator.smoothing, float(smoothing)) << text;
    }
    std::vector<std::string> msgs;
    const Config c = parse_config(R"({"user_height_m": 0.49, "smoothing": -0.01})", "out.json", "/", &msgs);
    EXPECT_EQ(msgs.size(), 2u);
    EXPECT_EQ(c.estimator.user_height_m, Config{}.estimator.user_height_m);
    EXPECT_TRUE(c.estimator.auto_height);  // a height refused leaves the default: measured
    EXPECT_EQ(c.estimator.smoothing, Config{}.estimator.smoothing);
}

TEST(LayerConfig, OnlyExtensionsTheLayerImplementsAreAccepted) {
    std::vector<std::string> msgs;
    const Config c = parse_config(R"({"extensions": ["XR_HTC_body_tracking", "XR_BD_body_tracking"]})", "ext.json", "/x",
                                  &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("XR_FB_body_tracking, XR_META_body_tracking_full_body, XR_HTC_body_tracking (found"),
              std::string::npos)
        << msgs[0];
    EXPECT_EQ(c.extensions, Config{}.extensions);
}

TEST(LayerConfig, UnknownKeysAndBrokenJsonAreReported) {
    std::vector<std::string> msgs;
    parse_config(R"({"recrod": "x.csv"})", "typo.json", "/", &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("unknown key \"recrod\""), std::string::npos);
    msgs.clear();
    const Config c = parse_config("{\"record\": ", "broken.json", "/", &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("broken.json: not valid JSON"), std::string::npos);
    EXPECT_EQ(c.record, "");
    msgs.clear();
    parse_config("[1, 2]", "array.json", "/", &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("expected a JSON object"), std::string::npos);
}

// A number beyond double's range makes nlohmann::json throw out_of_range (not parse_error): it
// must be reported like any broken file, not escape (it failed the app's xrCreateInstance).
TEST(LayerConfig, NumberOutOfRangeIsReportedNotThrown) {
    std::vector<std::string> msgs;
    Config c;
    EXPECT_NO_THROW(c = parse_config(R"({"user_height_m": 1e400, "record": "x.csv"})", "huge.json", "/", &msgs));
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("huge.json: not valid JSON"), std::string::npos) << msgs[0];
    EXPECT_EQ(c.estimator.user_height_m, Config{}.estimator.user_height_m);
    EXPECT_EQ(c.record, "");
}

TEST(LayerConfig, ShippedDefaultConfigIsClean) {
    std::vector<std::string> msgs;
    const Config c = intentbody::layer::load_config_file(std::string(INTENTBODY_SOURCE_DIR) + "/manifest/intentbody.json", &msgs);
    EXPECT_TRUE(msgs.empty()) << msgs.front();
    // The default config decides seated or standing by itself, with the shipped models.
    EXPECT_TRUE(c.auto_mode);
    EXPECT_EQ(c.model, "");
    EXPECT_EQ(c.seated_model, "");
    EXPECT_EQ(c.standing_model, "");
}

// A config that names no model gets the shipped model of its mode (issue 15: a standing-direct
// config without "model" used to leave bodies inactive forever).
TEST(LayerConfig, NoModelMeansTheModesShippedModel) {
    const std::string dir = testing_support::make_temp_dir("config-no-model");
    for (const char* mode : {"standing-direct", "seated-intent"}) {
        testing_support::write_text(dir + "/c.json", std::string("{\"mode\": \"") + mode + "\"}");
        setenv("INTENTBODY_CONFIG", (dir + "/c.json").c_str(), 1);
        std::vector<std::string> msgs;
        const Config c = intentbody::layer::load_layer_config("", &msgs);
        EXPECT_TRUE(msgs.empty()) << msgs.front();
        EXPECT_EQ(std::filesystem::path(c.model).filename(), std::string(mode) + ".safetensors");
        EXPECT_TRUE(std::filesystem::exists(c.model)) << c.model;
    }
    unsetenv("INTENTBODY_CONFIG");
}

// "auto" (the default, and what no "mode" means) runs both shipped models unless the config names
// them; a "model" without a "mode" is that model seated, as before; "model" in auto mode is named
// as ignored.
TEST(LayerConfig, AutoModeRunsBothShippedModels) {
    const std::string dir = testing_support::make_temp_dir("config-auto");
    struct Case {
        const char* json;
        bool auto_mode;
        const char* seated;    // file name of seated_model (auto) or model (fixed)
        const char* standing;  // file name of standing_model (auto)
        const char* message;
    };
    const Case cases[] = {
        {"{}", true, "seated-intent.safetensors", "standing-direct.safetensors", nullptr},
        {R"({"mode": "auto"})", true, "seated-intent.safetensors", "standing-direct.safetensors", nullptr},
        {R"({"standing_model": "mine.safetensors"})", true, "seated-intent.safetensors", "mine.safetensors", nullptr},
        {R"({"model": "old.safetensors"})", false, "old.safetensors", "", nullptr},
        {R"({"mode": "auto", "model": "old.safetensors"})", true, "seated-intent.safetensors", "standing-direct.safetensors",
         "\"model\" is for \"mode\" \"seated-intent\" or \"standing-direct\""},
    };
    for (const Case& k : cases) {
        testing_support::write_text(dir + "/c.json", k.json);
        setenv("INTENTBODY_CONFIG", (dir + "/c.json").c_str(), 1);
        std::vector<std::string> msgs;
        const Config c = intentbody::layer::load_layer_config("", &msgs);
        EXPECT_EQ(c.auto_mode, k.auto_mode) << k.json;
        if (k.message) {
            EXPECT_TRUE(any_contains(msgs, k.message)) << k.json;
        } else {
            EXPECT_TRUE(msgs.empty()) << k.json << ": " << msgs.front();
        }
        if (k.auto_mode) {
            EXPECT_EQ(std::filesystem::path(c.seated_model).filename(), k.seated) << k.json;
            EXPECT_EQ(std::filesystem::path(c.standing_model).filename(), k.standing) << k.json;
        } else {
            EXPECT_EQ(std::filesystem::path(c.model).filename(), k.seated) << k.json;
            EXPECT_TRUE(c.estimator.seated) << k.json;
        }
    }
    unsetenv("INTENTBODY_CONFIG");
}

TEST(LayerConfig, EnvironmentOverridesAndMissingFile) {
    const std::string dir = testing_support::make_temp_dir("config");
    testing_support::write_text(dir + "/c.json", R"({"record": "a.csv", "log_level": "warn"})");
    setenv("INTENTBODY_CONFIG", (dir + "/c.json").c_str(), 1);
    setenv("INTENTBODY_RECORD", "/tmp/override.csv", 1);
    setenv("INTENTBODY_LOG", "debug", 1);
    std::vector<std::string> msgs;
    Config c = intentbody::layer::load_layer_config("", &msgs);
    EXPECT_TRUE(msgs.empty());
    EXPECT_EQ(c.source, dir + "/c.json");
    EXPECT_EQ(c.record, "/tmp/override.csv");
    EXPECT_EQ(c.log_level, LogLevel::Debug);
    EXPECT_FALSE(c.deterministic);
    setenv("INTENTBODY_DETERMINISTIC", "1", 1);
    EXPECT_TRUE(intentbody::layer::load_layer_config("", &msgs).deterministic);
    setenv("INTENTBODY_DETERMINISTIC", "yes", 1);
    EXPECT_FALSE(intentbody::layer::load_layer_config("", &msgs).deterministic);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("INTENTBODY_DETERMINISTIC is \"yes\", expected 1 or 0"), std::string::npos) << msgs[0];
    unsetenv("INTENTBODY_DETERMINISTIC");
    msgs.clear();
    // A log level the layer does not know is reported and the file's level kept.
    setenv("INTENTBODY_LOG", "verbose", 1);
    msgs.clear();
    c = intentbody::layer::load_layer_config("", &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("INTENTBODY_LOG is \"verbose\""), std::string::npos) << msgs[0];
    EXPECT_EQ(c.log_level, LogLevel::Warn);
    unsetenv("INTENTBODY_RECORD");
    unsetenv("INTENTBODY_LOG");
    setenv("INTENTBODY_CONFIG", (dir + "/missing.json").c_str(), 1);
    msgs.clear();
    c = intentbody::layer::load_layer_config("", &msgs);
    ASSERT_EQ(msgs.size(), 1u);
    EXPECT_NE(msgs[0].find("missing.json: cannot open"), std::string::npos);
    EXPECT_EQ(c.record, "");
    unsetenv("INTENTBODY_CONFIG");
}

}  // namespace

// describe_config (what `intentbody doctor` prints): every key of the table once, with the value
// the config holds.
TEST(LayerConfig, DescribeShowsEveryKeyWithItsValue) {
    std::vector<std::string> msgs;
    const Config c = parse_config(R"({"mode": "standing-direct", "weights": "bf16", "still_body": 0.25,
        "extensions": ["XR_HTC_body_tracking"]})", "d.json", "/x", &msgs);
    ASSERT_TRUE(msgs.empty()) << msgs.front();
    const auto rows = intentbody::layer::describe_config(c);
    std::map<std::string, std::string> by_key(rows.begin(), rows.end());
    EXPECT_EQ(by_key.size(), rows.size());  // each key once
    for (const char* key : {"record", "log_level", "log_file", "model", "mode", "user_height_m", "weights", "kernels",
                            "smoothing", "foot_lock", "still_feet", "still_body", "elbow_from_hand", "extensions",
                            "override_runtime_body_tracking"})
        EXPECT_EQ(by_key.count(key), 1u) << key;
    EXPECT_EQ(by_key["mode"], "standing-direct");
    EXPECT_EQ(by_key["weights"], "bf16");
    EXPECT_EQ(by_key["still_body"], "0.25");
    EXPECT_EQ(by_key["extensions"], "XR_HTC_body_tracking");
    EXPECT_EQ(by_key["kernels"], "auto");
    EXPECT_EQ(by_key["record"], "(off)");
}
