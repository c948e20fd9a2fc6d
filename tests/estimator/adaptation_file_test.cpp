// A user's adaptation beside the base model (model_file.h): the file round-trips, is refused on
// another model, another shape or bad bytes with the file and field named, a format 1 file (the
// readouts only) keeps the base's input normalisation, and the estimator switches to the adapted
// weights mid-stream without restarting its recurrent state.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "estimator/rotation.h"
#include "training/random_model.h"

using namespace intentbody;

namespace {

// The base's weights with the readouts and the input normalisation changed.
Adaptation shifted(const Model& m, float by) {
    Adaptation a;
    a.weights = adapted_weights(m);
    AdaptedWeights& w = a.weights;
    w.pose.weight *= 0.5f;
    w.pose.bias.array() += by;
    w.root.bias.array() -= by;
    w.pose_in_mean.array() += by;
    w.pose_in_std *= 1.f + by;
    a.base_fingerprint = model_fingerprint(m);
    a.about_json = R"({"test":true})";
    return a;
}

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("ib-adapt-" + std::to_string(std::random_device{}()) + "-" + name)).string();
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

TrackingSample sample(double t) {
    TrackingSample s;
    s.t = t;
    s.head.position = Eigen::Vector3f(0.05f * float(std::sin(3 * t)), 1.2f, 0.f);
    s.head.orientation = yaw_quat(0.2f * float(std::sin(2 * t)));
    s.left.position = Eigen::Vector3f(-0.25f, 0.9f + 0.2f * float(std::sin(4 * t)), -0.3f);
    s.right.position = Eigen::Vector3f(0.25f, 0.9f, -0.3f);
    s.flags = kAllValid;
    return s;
}

}  // namespace

TEST(AdaptationFile, RoundTripsAndAppliesToItsModelOnly) {
    const Model base = random_model(16, 3);
    const Adaptation a = shifted(base, 0.25f);
    const std::string path = temp_path("rt.safetensors");
    save_adaptation(path, a);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    const Adaptation b = load_adaptation(path, AdaptationBase(base));
    EXPECT_EQ(b.weights.pose_in_mean, a.weights.pose_in_mean);
    EXPECT_EQ(b.weights.pose_in_std, a.weights.pose_in_std);
    EXPECT_EQ(b.weights.pose.weight, a.weights.pose.weight);
    EXPECT_EQ(b.weights.pose.bias, a.weights.pose.bias);
    EXPECT_EQ(b.weights.root.weight, a.weights.root.weight);
    EXPECT_EQ(b.weights.root.bias, a.weights.root.bias);
    EXPECT_EQ(b.base_fingerprint, model_fingerprint(base));
    EXPECT_EQ(b.about_json, R"({"test":true})");
    Model adapted = base;
    apply_adaptation(b, &adapted);
    EXPECT_EQ(adapted.pose.fc.bias, a.weights.pose.bias);
    EXPECT_EQ(adapted.pose.in_std, a.weights.pose_in_std);
    EXPECT_NE(model_fingerprint(adapted), model_fingerprint(base));

    // Another model (same shapes, other weights): refused, both fingerprints named.
    const Model other = random_model(16, 4);
    const std::string msg = message_of([&] { load_adaptation(path, AdaptationBase(other)); });
    EXPECT_NE(msg.find(path + ": base_fingerprint: expected " + model_fingerprint(other)), std::string::npos) << msg;
    EXPECT_NE(msg.find(model_fingerprint(base) + ": it was fit to another model"), std::string::npos) << msg;
    // Another hidden size: the fingerprint already differs; with a forged fingerprint the shape is named.
    Model wide = random_model(24, 3);
    AdaptationBase forged(wide);
    forged.fingerprint = model_fingerprint(base);
    const std::string shape = message_of([&] { load_adaptation(path, forged); });
    EXPECT_NE(shape.find("tensor pose.fc.weight: expected shape [75, 24]"), std::string::npos) << shape;
    std::filesystem::remove(path);
}

TEST(AdaptationFile, BadFilesAreNamed) {
    const Model base = random_model(16, 3);
    const AdaptationBase ab(base);
    const std::string missing = temp_path("missing.safetensors");
    EXPECT_NE(message_of([&] { load_adaptation(missing, ab); }).find(missing + ": file: expected a readable adaptation file"),
              std::string::npos);
    // A model file is not an adaptation file.
    const std::string model = serialize_model(base);
    EXPECT_NE(message_of([&] { parse_adaptation(model, "m.safetensors", ab); })
                  .find("m.safetensors: __metadata__.intentbody_adaptation: expected a string"),
              std::string::npos);
    // Truncated.
    const std::string path = temp_path("cut.safetensors");
    save_adaptation(path, shifted(base, 0.1f));
    std::string bytes;
    {
        std::ifstream f(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(f), {});
    }
    const std::string cut = bytes.substr(0, bytes.size() - 100);
    EXPECT_NE(message_of([&] { parse_adaptation(cut, "cut", ab); }).find("cut: tensor "), std::string::npos)
        << message_of([&] { parse_adaptation(cut, "cut", ab); });
    // Non-finite weights are refused at save time by nothing, at load time by the reader.
    Adaptation nan = shifted(base, 0.1f);
    nan.weights.pose.weight(1, 2) = std::numeric_limits<float>::quiet_NaN();
    save_adaptation(path, nan);
    EXPECT_NE(message_of([&] { load_adaptation(path, ab); }).find("tensor pose.fc.weight: expected finite values"),
              std::string::npos);
    Adaptation flat = shifted(base, 0.1f);
    flat.weights.pose_in_std[4] = 0.f;
    save_adaptation(path, flat);
    EXPECT_NE(message_of([&] { load_adaptation(path, ab); }).find("tensor pose.in_std: expected values > 0, found 0.000000 at index 4"),
              std::string::npos)
        << message_of([&] { load_adaptation(path, ab); });
    std::filesystem::remove(path);
}

TEST(AdaptationFile, EstimatorSwitchesWeightsWithoutRestarting) {
    const Model base = random_model(16, 3);
    Adaptation a = shifted(base, 0.25f);
    // The readouts alone here, so that the state built before the switch is the adapted model's too.
    a.weights.pose_in_mean = base.pose.in_mean;
    a.weights.pose_in_std = base.pose.in_std;
    Model adapted = base;
    apply_adaptation(a, &adapted);
    EstimatorOptions o;
    o.storage = WeightStorage::kFloat32;
    Estimator switched(base, o), from_start(adapted, o), never(base, o);
    BodyFrame f;
    int k = 0;
    for (; k < 60; ++k) {
        const TrackingSample s = sample(k / 72.0);
        switched.push(s, &f);
        from_start.push(s, &f);
        never.push(s, &f);
    }
    const auto pose_of = [](const Estimator& e) {
        return Eigen::Map<const Eigen::VectorXf>(e.last_pose_vector(), 75).eval();
    };
    EXPECT_GT((pose_of(switched) - pose_of(from_start)).norm(), 0.1f);
    switched.set_adapted_weights(a.weights);
    for (; k < 120; ++k) {
        const TrackingSample s = sample(k / 72.0);
        switched.push(s, &f);
        from_start.push(s, &f);
        never.push(s, &f);
        // The pose LSTM's state never restarted: its output through the new readout is the adapted
        // model's from the first frame after the switch.
        EXPECT_LT((pose_of(switched) - pose_of(from_start)).norm(), 1e-4f) << "frame " << k;
    }
    // Back to the base's own weights: the base's output again, as if nothing had happened.
    switched.set_adapted_weights(adapted_weights(base));
    switched.push(sample(k / 72.0), &f);
    never.push(sample(k / 72.0), &f);
    EXPECT_LT((pose_of(switched) - pose_of(never)).norm(), 1e-4f);
    // A readout of another shape: refused, nothing changed.
    AdaptedWeights wrong = a.weights;
    wrong.pose.weight.conservativeResize(74, Eigen::NoChange);
    EXPECT_THROW(switched.set_adapted_weights(wrong), std::invalid_argument);
    AdaptedWeights short_input = a.weights;
    short_input.pose_in_std.conservativeResize(short_input.pose_in_std.size() - 1);
    EXPECT_THROW(switched.set_adapted_weights(short_input), std::invalid_argument);
    switched.push(sample((k + 1) / 72.0), &f);
    never.push(sample((k + 1) / 72.0), &f);
    EXPECT_LT((pose_of(switched) - pose_of(never)).norm(), 1e-4f);
}

TEST(AdaptationFile, EstimatorTakesTheAdaptedInputNormalisation) {
    const Model base = random_model(16, 3);
    const Adaptation a = shifted(base, 0.25f);
    Model adapted = base;
    apply_adaptation(a, &adapted);
    EstimatorOptions o;
    o.storage = WeightStorage::kFloat32;
    Estimator switched(base, o), from_start(adapted, o), never(base, o);
    switched.set_adapted_weights(a.weights);  // before the first frame: the adapted model throughout
    BodyFrame f;
    const auto pose_of = [](const Estimator& e) { return Eigen::Map<const Eigen::VectorXf>(e.last_pose_vector(), 75).eval(); };
    for (int k = 0; k < 40; ++k) {
        const TrackingSample s = sample(k / 72.0);
        switched.push(s, &f);
        from_start.push(s, &f);
        never.push(s, &f);
        EXPECT_LT((pose_of(switched) - pose_of(from_start)).norm(), 1e-4f) << "frame " << k;
    }
    EXPECT_GT((pose_of(switched) - pose_of(never)).norm(), 0.1f);
}
