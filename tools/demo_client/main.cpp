// intentbody-demo: runs a headless OpenXR session through the loader (with the IntentBody layer
// when it is installed or found as an implicit layer), has the layer record head and hands, then
// prints a summary of the recording.
//
//   intentbody-demo [--frames N] [--record out.csv] [--body OUT_DIR [--model M.safetensors] [--mode MODE]]
// With --body, the client also enables XR_FB_body_tracking (+ full body) and writes the located
// joints and an SVG sheet into OUT_DIR (body_demo.h).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "body_demo.h"
#include "headless_client.h"
#include "recording_summary.h"

int main(int argc, char** argv) {
    demo::ClientOptions opt;
    std::string record = "intentbody-demo-recording.csv";
    std::string body_dir, model, mode;  // mode "": the model's own
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--frames" && i + 1 < argc) opt.frames = std::atoi(argv[++i]);
        else if (a == "--record" && i + 1 < argc) record = argv[++i];
        else if (a == "--body" && i + 1 < argc) body_dir = argv[++i];
        else if (a == "--model" && i + 1 < argc) model = argv[++i];
        else if (a == "--mode" && i + 1 < argc) mode = argv[++i];
        else {
            std::fprintf(stderr,
                         "usage: intentbody-demo [--frames N] [--record out.csv] [--body OUT_DIR [--model M] [--mode MODE]]\n");
            return 64;
        }
    }
    demo::BodyDemo body;
    if (!body_dir.empty() && !body.prepare(body_dir, model, mode, &opt)) return 3;
    // The layer reads INTENTBODY_RECORD when the instance is created (same process).
    setenv("INTENTBODY_RECORD", record.c_str(), 1);
    const demo::ClientResult r = demo::run_headless_client(opt);
    if (!r.ok) {
        std::fprintf(stderr, "intentbody-demo: %s\n", r.error.c_str());
        return 1;
    }
    std::printf("intentbody-demo: %d frames on '%s'\n", r.frames, r.runtime_name.c_str());
    try {
        const intentbody::Recording rec = intentbody::read_recording(record);
        std::printf("recorded by the layer: %s\n", record.c_str());
        demo::print_recording_summary(stdout, rec);
        if (!body_dir.empty() && !body.finish(record)) return 4;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "intentbody-demo: no recording from the layer (is it installed/enabled?): %s\n", e.what());
        return 2;
    }
    return 0;
}
