// intentbody-demo: runs a headless OpenXR session through the loader (with the IntentBody layer
// when it is installed or found as an implicit layer), has the layer record head and hands, then
// prints a summary of the recording.
//
//   intentbody-demo [--frames N] [--record out.csv]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "headless_client.h"
#include "recording_summary.h"

int main(int argc, char** argv) {
    demo::ClientOptions opt;
    std::string record = "intentbody-demo-recording.csv";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--frames" && i + 1 < argc) opt.frames = std::atoi(argv[++i]);
        else if (a == "--record" && i + 1 < argc) record = argv[++i];
        else {
            std::fprintf(stderr, "usage: intentbody-demo [--frames N] [--record out.csv]\n");
            return 64;
        }
    }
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
    } catch (const std::exception& e) {
        std::fprintf(stderr, "intentbody-demo: no recording from the layer (is it installed/enabled?): %s\n", e.what());
        return 2;
    }
    return 0;
}
