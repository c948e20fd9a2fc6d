// `intentbody doctor` run as a user would, against the build tree's layer manifest and the mock
// runtime: all good -> exit 0 and every check reported; each broken part -> exit 1 and a line
// that names it and what to do.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "support/process.h"

namespace ts = testing_support;

namespace {

struct Doctor {
    std::string dir = ts::make_temp_dir("doctor");
    std::map<std::string, std::string> env;
    Doctor() {
        const std::string b = INTENTBODY_BINARY_DIR, empty = dir + "/empty";
        ts::write_text(empty + "/.keep", "");
        ts::write_text(dir + "/layer.json", R"({"mode": "standing-direct"})");
        env = {{"HOME", dir},
               {"XDG_CONFIG_DIRS", empty},
               {"XDG_CONFIG_HOME", empty},
               {"XDG_DATA_HOME", empty},
               {"XDG_DATA_DIRS", b + "/share"},
               {"XR_RUNTIME_JSON", b + "/tests/mock_runtime/mock_runtime.json"},
               {"INTENTBODY_CONFIG", dir + "/layer.json"}};
    }
    ts::ProcessResult run() const { return ts::run_process({INTENTBODY_CLI, "doctor"}, env, dir); }
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Doctor, AllGoodSaysSoAndShowsEveryPart) {
    const Doctor d;
    const auto r = d.run();
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_TRUE(has(r.out, "runtime   ok       IntentBody mock runtime")) << r.out;
    std::string manifest_line = "layer     ok       ";
    manifest_line.append(INTENTBODY_BINARY_DIR).append("/share/openxr/1/api_layers/implicit.d/");
    EXPECT_TRUE(has(r.out, manifest_line)) << r.out;
    EXPECT_TRUE(has(r.out, "mode = standing-direct")) << r.out;
    EXPECT_TRUE(has(r.out, "standing-direct.safetensors")) << r.out;  // the mode's shipped model, found
    EXPECT_TRUE(has(r.out, "us per frame")) << r.out;
    EXPECT_TRUE(has(r.out, "XR_FB_body_tracking: served by the layer")) << r.out;
    EXPECT_TRUE(has(r.out, "an instance with the layer's extensions, on IntentBody mock runtime")) << r.out;
    EXPECT_TRUE(has(r.out, "body tracking will work")) << r.out;
}

TEST(Doctor, DisabledLayerIsAProblemWithItsFix) {
    Doctor d;
    d.env.emplace("DISABLE_XR_APILAYER_INTENTBODY_full_body", "1");
    const auto r = d.run();
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_TRUE(has(r.out, "fix: unset DISABLE_XR_APILAYER_INTENTBODY_full_body")) << r.out;
    EXPECT_TRUE(has(r.out, "the loader lists none of the layer's extensions")) << r.out;
}

TEST(Doctor, MissingLayerRuntimeAndModelAreNamed) {
    Doctor d;
    d.env["XDG_DATA_DIRS"] = d.dir + "/empty";
    d.env["XR_RUNTIME_JSON"] = d.dir + "/no-runtime.json";
    ts::write_text(d.dir + "/layer.json", R"({"model": "missing.safetensors", "weights": "fp16"})");
    const auto r = d.run();
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_TRUE(has(r.out, "no-runtime.json (XR_RUNTIME_JSON) is not a runtime manifest")) << r.out;
    EXPECT_TRUE(has(r.out, "no implicit-layer manifest of XR_APILAYER_INTENTBODY_full_body")) << r.out;
    EXPECT_TRUE(has(r.out, "cannot load " + d.dir + "/missing.safetensors")) << r.out;
    EXPECT_TRUE(has(r.out, "key \"weights\" must be one of the strings")) << r.out;
    EXPECT_TRUE(has(r.out, "the loader cannot list instance extensions")) << r.out;
}
