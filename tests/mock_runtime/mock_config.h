// The mock runtime's configuration: a JSON file named by INTENTBODY_MOCK_CONFIG (all keys optional).
//   script             recording CSV to replay (relative to the config file); "" = procedural motion
//   rate_hz            display rate (default 90)
//   paced              sleep in xrWaitFrame to keep the rate (default true; false = as fast as asked)
//   display_time       xrWaitFrame reports predicted display times (default true; false = 0, as
//                      headless Monado does)
//   loop               loop the script at its end (default true; false = hold the last sample)
//   exit_after_frames  request exit (STOPPING) after this many frames; 0 = never
//   extensions         extra extension names to advertise (e.g. "XR_FB_body_tracking")
//   interaction_profile the controllers' native profile (default oculus/touch_controller)
//   has_stage          offer a STAGE space (default true)
//   log                file that also receives the log of rejected calls
//   trace              file receiving one line per action-space location and per submitted frame
#pragma once
#include <string>
#include <vector>

namespace mock {

struct Config {
    std::string script;
    double rate_hz = 90.0;
    bool paced = true;
    bool display_time = true;
    bool loop = true;
    long exit_after_frames = 0;
    std::vector<std::string> extensions;
    std::string interaction_profile = "/interaction_profiles/oculus/touch_controller";
    bool has_stage = true;
    std::string log;
    std::string trace;
};

// Reads INTENTBODY_MOCK_CONFIG (defaults when unset). Problems go to `out_errors`.
Config load_config(std::vector<std::string>* out_errors);

}  // namespace mock
