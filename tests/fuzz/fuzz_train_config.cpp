// The training config (training/train_model.h): TrainConfig::from_json on the bytes; a config it
// accepts must survive to_json and from_json again unchanged (what a checkpoint stores and a
// resumed run compares). std::invalid_argument is the documented refusal; anything else escaping
// is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "training/train_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    intentbody::TrainConfig config;
    try {
        config = intentbody::TrainConfig::from_json(text, "fuzz.train.json");
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const std::string json = config.to_json();
    if (intentbody::TrainConfig::from_json(json, "fuzz.train.json (written)").to_json() != json) std::abort();
    return 0;
}
