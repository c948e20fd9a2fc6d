// Writes the model-file seeds into the folder given: a tiny model (tiny.safetensors, with its check
// frames) and an adaptation of it (tiny.adapt.safetensors), made at build time instead of committed.
#include <cstdio>
#include <filesystem>
#include <string>

#include "estimator/model_file.h"
#include "fuzz_seeds.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_seed_model DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    std::filesystem::create_directories(dir);
    const intentbody::Model model = fuzz_seeds::tiny_model();
    intentbody::Adaptation a;
    a.weights = intentbody::adapted_weights(model);
    a.weights.pose.bias.array() += 0.125f;
    a.weights.pose_in_std *= 1.25f;
    a.base_fingerprint = intentbody::model_fingerprint(model);
    a.about_json = R"({"seed":"fuzz"})";
    intentbody::save_adaptation(dir + "/tiny.adapt.safetensors", a);
    intentbody::save_model(dir + "/tiny.safetensors", model);
    return 0;
}
