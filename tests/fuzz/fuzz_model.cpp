// Model files (estimator/model_file.h): every input is read as a model (safetensors header, the
// intentbody metadata, the tensors and their check frames replayed) and as an adaptation of two
// bases, a tiny model (the one fuzz_seed_model writes the adaptation seed for, so valid files reach
// the fingerprint check) and the shipped seated model. ModelError is the documented refusal;
// anything else escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "estimator/model_file.h"
#include "fuzz_seeds.h"

namespace {

struct Bases {
    intentbody::AdaptationBase tiny{fuzz_seeds::tiny_model()};
    intentbody::AdaptationBase shipped{intentbody::load_model(INTENTBODY_SOURCE_DIR "/models/seated-intent.safetensors")};
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::unique_ptr<Bases> bases = std::make_unique<Bases>();
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        intentbody::Model m = intentbody::parse_model(bytes, "fuzz.safetensors");
        // A file that loads serialises again (what save_model does before writing).
        (void)intentbody::serialize_model(m);
    } catch (const intentbody::ModelError&) {
    }
    for (const intentbody::AdaptationBase* base : {&bases->tiny, &bases->shipped}) {
        try {
            (void)intentbody::parse_adaptation(bytes, "fuzz.adapt.safetensors", *base);
        } catch (const intentbody::ModelError&) {
        }
    }
    return 0;
}
