#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>

#include "estimator/estimator.h"
#include "estimator/model_file.h"
#include "training/random_model.h"

using namespace intentbody;
using json = nlohmann::json;

namespace {

struct Parts {
    json header;
    std::string data;
};

Parts split(const std::string& b) {
    uint64_t n;
    std::memcpy(&n, b.data(), 8);
    return {json::parse(b.substr(8, n)), b.substr(8 + n)};
}

std::string join(const Parts& p) {
    const std::string h = p.header.dump();
    const uint64_t n = h.size();
    return std::string(reinterpret_cast<const char*>(&n), 8) + h + p.data;
}

const std::string& good_bytes() {
    static const std::string b = serialize_model(random_model(8, 1));
    return b;
}

std::string edited(const std::function<void(Parts&)>& edit) {
    Parts p = split(good_bytes());
    edit(p);
    return join(p);
}

json description(const Parts& p) { return json::parse(p.header["__metadata__"]["intentbody"].get<std::string>()); }
void set_description(Parts& p, const json& d) { p.header["__metadata__"]["intentbody"] = d.dump(); }

// The error names the file, then contains every expected fragment.
void expect_error(const std::string& bytes, std::initializer_list<const char*> fragments) {
    try {
        parse_model(bytes, "bad.safetensors");
        ADD_FAILURE() << "no error; expected " << *fragments.begin();
    } catch (const ModelError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind("bad.safetensors: ", 0), 0u) << msg;
        for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
}

}  // namespace

TEST(ModelFile, SaveLoadRoundTrip) {
    Model m = random_model(8, 2, 2, RotationRep::kSixD, "paper30+ori");
    m.meta.frame_rate_hz = 60.0;
    m.meta.mode = "seated-intent";
    m.meta.root_output = RootOutput::kSeatOffset;
    m.meta.feature_frame = FeatureFrame::kRoom;
    m.meta.provenance_json = R"({"command":"train","seed":4})";
    const std::string path = std::string(INTENTBODY_BINARY_DIR) + "/model_roundtrip.safetensors";
    save_model(path, m);
    const Model r = load_model(path);
    EXPECT_EQ(r.meta.frame_rate_hz, 60.0);
    EXPECT_EQ(r.meta.rotation, RotationRep::kSixD);
    EXPECT_EQ(r.meta.feature_set, "paper30+ori");
    EXPECT_EQ(r.meta.feature_frame, FeatureFrame::kRoom);
    for (FeatureFrame f : {FeatureFrame::kBodyRelative, FeatureFrame::kHead}) {  // every frame survives the file
        m.meta.feature_frame = f;
        save_model(path, m);
        EXPECT_EQ(load_model(path).meta.feature_frame, f);
    }
    EXPECT_EQ(r.meta.mode, "seated-intent");
    EXPECT_EQ(r.meta.root_output, RootOutput::kSeatOffset);
    EXPECT_EQ(r.meta.input_scale, InputScale::kNone);  // absent from the file: the room's metres
    m.meta.input_scale = InputScale::kUserHeight;
    save_model(path, m);
    EXPECT_EQ(load_model(path).meta.input_scale, InputScale::kUserHeight);
    EXPECT_EQ(json::parse(r.meta.provenance_json)["seed"], 4);
    EXPECT_EQ(r.skeleton.names, m.skeleton.names);
    EXPECT_EQ(r.skeleton.offsets, m.skeleton.offsets);
    ASSERT_EQ(r.pose.lstm.size(), 2u);
    EXPECT_EQ(r.pose.lstm[1].w_ih, m.pose.lstm[1].w_ih);
    EXPECT_EQ(r.root.fc.weight, m.root.fc.weight);
    EXPECT_EQ(r.pose.out_std, m.pose.out_std);
    // Data starts 8-byte aligned, as the safetensors reference writer does.
    uint64_t n;
    std::memcpy(&n, good_bytes().data(), 8);
    EXPECT_EQ((8 + n) % 8, 0u);
}

TEST(ModelFile, MissingFile) {
    try {
        load_model("/nonexistent/model.safetensors");
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/model.safetensors: file"), std::string::npos);
    }
}

TEST(ModelFile, SaveRefusesInconsistentModel) {
    Model m = random_model(8, 3);
    m.root.fc.bias.resize(4);
    EXPECT_THROW(save_model(std::string(INTENTBODY_BINARY_DIR) + "/never.safetensors", m), ModelError);
}

TEST(ModelFileCorrupt, Truncated) { expect_error("abc", {"header length", "8 bytes"}); }

TEST(ModelFileCorrupt, HeaderLengthBeyondFile) {
    std::string b = good_bytes();
    const uint64_t huge = b.size();
    std::memcpy(b.data(), &huge, 8);
    expect_error(b, {"header length", "expected at most"});
}

TEST(ModelFileCorrupt, HeaderNotJson) {
    std::string b = good_bytes();
    b[9] = '#';
    expect_error(b, {"header: expected JSON"});
}

TEST(ModelFileCorrupt, NoMetadata) {
    expect_error(edited([](Parts& p) { p.header.erase("__metadata__"); }), {"__metadata__.intentbody"});
}

TEST(ModelFileCorrupt, UnsupportedDtype) {
    expect_error(edited([](Parts& p) { p.header["pose.fc.bias"]["dtype"] = "I32"; }),
                 {"tensor pose.fc.bias dtype", "F32", "found I32"});
}

TEST(ModelFileCorrupt, OffsetsOutsideData) {
    expect_error(edited([](Parts& p) {
                     p.header["root.out_std"]["data_offsets"] = {p.data.size() - 4, p.data.size() + 8};
                 }),
                 {"tensor root.out_std data_offsets", "data size"});
}

TEST(ModelFileCorrupt, ByteCountDisagreesWithShape) {
    expect_error(edited([](Parts& p) { p.header["pose.fc.weight"]["shape"] = {75, 9}; }),
                 {"tensor pose.fc.weight data_offsets", "bytes for shape [75, 9]"});
}

TEST(ModelFileCorrupt, WrongShape) {
    expect_error(edited([](Parts& p) { p.header["pose.fc.weight"]["shape"] = {8, 75}; }),
                 {"tensor pose.fc.weight", "expected shape [75, 8]", "found [8, 75]"});
}

TEST(ModelFileCorrupt, MissingTensor) {
    expect_error(edited([](Parts& p) { p.header.erase("root.fc.bias"); }), {"tensor root.fc.bias", "missing"});
}

TEST(ModelFileCorrupt, NonFiniteValue) {
    expect_error(edited([](Parts& p) {
                     const size_t at = p.header["pose.lstm.weight_hh_l0"]["data_offsets"][0].get<size_t>() + 4 * 5;
                     const float nan = NAN;
                     std::memcpy(p.data.data() + at, &nan, 4);
                 }),
                 {"tensor pose.lstm.weight_hh_l0", "finite values", "index 5"});
}

TEST(ModelFileCorrupt, UnknownTensor) {
    expect_error(edited([](Parts& p) {
                     const size_t at = p.data.size();
                     p.data.append(16, '\0');
                     p.header["pose.extra"] = {{"dtype", "F32"}, {"shape", {4}}, {"data_offsets", {at, at + 16}}};
                 }),
                 {"tensor pose.extra", "unknown tensor"});
    // A stray deeper layer is unknown too (layers are counted from l0 without gaps).
    expect_error(edited([](Parts& p) {
                     const size_t at = p.data.size();
                     p.data.append(16, '\0');
                     p.header["pose.lstm.weight_ih_l7"] = {{"dtype", "F32"}, {"shape", {4}}, {"data_offsets", {at, at + 16}}};
                 }),
                 {"tensor pose.lstm.weight_ih_l7", "unknown tensor"});
}

TEST(ModelFileCorrupt, OverlappingTensors) {
    expect_error(edited([](Parts& p) {
                     p.header["pose.in_mean"]["data_offsets"] = p.header["pose.in_std"]["data_offsets"];
                 }),
                 {"non-overlapping"});
}

TEST(ModelFileCorrupt, ZeroStd) {
    expect_error(edited([](Parts& p) {
                     const size_t at = p.header["root.in_std"]["data_offsets"][0].get<size_t>();
                     std::memset(p.data.data() + at, 0, 4);
                 }),
                 {"tensor root.in_std", "values > 0"});
}

TEST(ModelFileCorrupt, WeightsThatDoNotReproduceTheStoredCheck) {
    // A finite, well-shaped file whose weights were altered after export (or exported with the
    // wrong layout): only the replay of the stored reference frames can tell.
    expect_error(edited([](Parts& p) {
                     const size_t at = p.header["pose.fc.bias"]["data_offsets"][0].get<size_t>() + 4 * 7;
                     float v;
                     std::memcpy(&v, p.data.data() + at, 4);
                     v += 0.5f;
                     std::memcpy(p.data.data() + at, &v, 4);
                 }),
                 {"tensor check.pose_output [0, 7]", "do not reproduce"});
    expect_error(edited([](Parts& p) { p.header.erase("check.input"); }), {"tensor check.input", "missing"});
}

TEST(ModelFileCorrupt, MetadataFields) {
    struct Case {
        const char* key;
        json value;
        const char* fragment;
    };
    const Case cases[] = {
        {"format_version", 2, "format_version: expected 1, found 2"},
        {"frame_rate_hz", -30.0, "frame_rate_hz"},
        {"frame_rate_hz", "fast", "frame_rate_hz"},
        {"rotation", "quaternion", "rotation: expected \"axis_angle\" or \"6d\", found \"quaternion\""},
        {"feature_frame", "world", "feature_frame: expected \"body\", \"room\" or \"head\", found \"world\""},
        {"feature_set", "paper54", "feature_set"},
        {"root_output", "velocity", "root_output: expected \"step\" or \"seat_offset\", found \"velocity\""},
        {"provenance", "text", "provenance"},
        {"input_scale", "arm_span", "input_scale: expected \"none\" or \"user_height\", found \"arm_span\""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.key);
        expect_error(edited([&](Parts& p) {
                         json d = description(p);
                         d[c.key] = c.value;
                         set_description(p, d);
                     }),
                     {c.fragment});
    }
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     d.erase("frame_rate_hz");
                     set_description(p, d);
                 }),
                 {"frame_rate_hz", "missing"});
}

TEST(ModelFileCorrupt, Skeleton) {
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     d["skeleton"]["parents"][3] = 7;
                     set_description(p, d);
                 }),
                 {"skeleton", "joint 3 'Spine2' has parent 7"});
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     d["skeleton"]["offsets"][2] = {1, 2};
                     set_description(p, d);
                 }),
                 {"skeleton.offsets", "[x, y, z]"});
    // A 24-joint skeleton no longer matches the 75-wide pose output.
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     for (const char* k : {"names", "parents", "offsets"}) d["skeleton"][k].erase(24);
                     set_description(p, d);
                 }),
                 {"tensor pose.fc.weight", "expected shape [72, 8]"});
}

// A shape whose element count overflows size_t must not pass the byte-count check (the product
// wraps to a small number) and then size a 2^66-element allocation.
TEST(ModelFileCorrupt, ShapeBeyondTheDataIsRefusedBeforeItOverflows) {
    expect_error(edited([](Parts& p) {
                     p.header["pose.lstm.weight_hh_l0"]["shape"] = {uint64_t(1) << 34, uint64_t(1) << 32};
                     p.header["pose.lstm.weight_hh_l0"]["data_offsets"] = {0, 0};
                 }),
                 {"tensor pose.lstm.weight_hh_l0 shape", "elements (the data size)", "[17179869184,4294967296]"});
    // 2^64 - 1 printed as -1 before.
    expect_error(edited([](Parts& p) { p.header["pose.fc.bias"]["shape"] = {~uint64_t(0)}; }),
                 {"tensor pose.fc.bias shape", "[18446744073709551615]"});
}

// nlohmann's get<int> wrapped 2^40 to 0 (a valid-looking parent) and read 1.7 as 1.
TEST(ModelFileCorrupt, IntegersAreNotWrappedOrTruncated) {
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     d["skeleton"]["parents"][3] = uint64_t(1) << 40;
                     set_description(p, d);
                 }),
                 {"skeleton.parents[3]: expected an integer from -1 to 25, found 1099511627776"});
    expect_error(edited([](Parts& p) {
                     json d = description(p);
                     d["format_version"] = 1.7;
                     set_description(p, d);
                 }),
                 {"format_version: expected 1, found 1.7"});
}

// A directory "opened" and reported a size of 2^63 on ext4/overlay: std::bad_alloc.
TEST(ModelFile, DirectoryIsNamedNotAllocated) {
    try {
        load_model(INTENTBODY_BINARY_DIR);
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find(std::string(INTENTBODY_BINARY_DIR) + ": file: expected a readable safetensors model, found is a directory"),
                  std::string::npos) << e.what();
    }
}
