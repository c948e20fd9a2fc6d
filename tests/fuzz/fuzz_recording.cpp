// The recording CSV (estimator/recording.h): parse_recording on the bytes, with and without
// allow_partial_last_line (how read_recording reads a file a killed writer left). A recording it
// accepts gets its note (partial_line_note). std::runtime_error is the documented refusal;
// anything else escaping is a bug.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "estimator/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    for (const bool partial : {false, true}) {
        try {
            const intentbody::Recording rec = intentbody::parse_recording(text, "fuzz.csv", partial);
            (void)intentbody::partial_line_note(rec, "fuzz.csv");
        } catch (const std::runtime_error&) {
        }
    }
    return 0;
}
