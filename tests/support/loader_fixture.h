// The fixture of the tests that run an app through the real loader, the layer and the mock runtime:
// skips when those are not built, and starts the app (environment, instance, optionally the session,
// and the functions of the body-tracking extensions it enabled).
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/xr_app.h"

namespace bt_test {

// The layer's config text: a model file, info logging, and any extra "key": value pairs.
inline std::string layer_config(const std::string& model, const std::string& extra = "") {
    return "{\"model\": \"" + model + "\", \"log_level\": \"info\"" + (extra.empty() ? "" : ", " + extra) + "}";
}

class LoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        if (!layer_built()) GTEST_SKIP() << "layer or mock runtime manifest not built";
        env.layer_config = layer_config(random_model_file());
    }

    // Applies `env` (a random model unless the test changed it) under `tag`, creates the instance
    // with `extensions`, the session if `with_session`, and loads the functions of the FB / HTC
    // extensions among `extensions`.
    ::testing::AssertionResult start(const std::string& tag, const std::vector<const char*>& extensions,
                                     bool with_session = true) {
        apply_env(env, tag);
        if (const XrResult r = app.create_instance(extensions); XR_FAILED(r))
            return ::testing::AssertionFailure() << "xrCreateInstance/xrGetSystem: XrResult " << int(r);
        if (with_session && !app.create_session()) return ::testing::AssertionFailure() << "session did not start";
        for (const char* e : extensions) {
            const std::string name = e;
            const XrResult r = name == XR_FB_BODY_TRACKING_EXTENSION_NAME    ? f.load_fb(app.instance)
                               : name == XR_HTC_BODY_TRACKING_EXTENSION_NAME ? f.load_htc(app.instance)
                                                                             : XR_SUCCESS;
            if (XR_FAILED(r)) return ::testing::AssertionFailure() << "functions of " << name << ": XrResult " << int(r);
        }
        return ::testing::AssertionSuccess();
    }

    Env env;
    XrApp app;
    BodyFns f;
};

}  // namespace bt_test
