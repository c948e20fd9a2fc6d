// The layer config (layer/config.h): parse_config on the bytes, as the layer reads its file at
// xrCreateInstance. It documents no exception at all (a bad file is messages and defaults), so
// anything escaping is a bug; the config it returns is described as `intentbody doctor` shows it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "layer/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> messages;
    const intentbody::layer::Config cfg = intentbody::layer::parse_config(text, "fuzz.json", "/fuzz/base", &messages);
    (void)intentbody::layer::describe_config(cfg);
    return 0;
}
