// The Debian package, as a user gets it: `cpack -G DEB` of this build tree, its contents (all under
// /usr, the manifest in the system's implicit-layer folder, no maintainer scripts, so removing
// it removes every file it installed), unpacked into a scratch root, and Khronos' hello_xr run
// against the mock runtime with the loader finding the layer there only.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "support/app_harness.h"

using namespace testing_support;
namespace fs = std::filesystem;

namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Package, DebianPackageInstallsTheLayerWhereTheLoaderFindsIt) {
    if (!exists("/usr/bin/dpkg-deb")) GTEST_SKIP() << "dpkg-deb not installed";
    const std::string out = make_temp_dir("package");
    const ProcessResult pack = run_process({INTENTBODY_CPACK, "-G", "DEB", "-B", out}, {}, build_dir(), 280);
    ASSERT_EQ(pack.exit_code, 0) << pack.out << pack.err;
    std::string deb;
    for (const auto& e : fs::directory_iterator(out))
        if (e.path().extension() == ".deb") deb = e.path().string();
    ASSERT_FALSE(deb.empty()) << "no .deb in " << out << ":\n" << pack.out;

    const ProcessResult list = run_process({"/usr/bin/dpkg-deb", "-c", deb}, {}, out);
    ASSERT_EQ(list.exit_code, 0) << list.err;
    for (const char* path : {"./usr/lib/libXrApiLayer_intentbody.so", "./usr/share/openxr/1/api_layers/implicit.d/XrApiLayer_intentbody.json",
                             "./usr/lib/intentbody.json", "./usr/share/intentbody/models/seated-intent.safetensors",
                             "./usr/share/intentbody/models/standing-direct.safetensors", "./usr/bin/intentbody"})
        EXPECT_TRUE(has(list.out, path)) << path << " not in the package:\n" << list.out;
    for (size_t at = 0; (at = list.out.find(" ./", at)) != std::string::npos; ++at)
        EXPECT_TRUE(list.out.compare(at, 6, " ./usr") == 0 || list.out.compare(at, 4, " ./\n") == 0)
            << "outside /usr: " << list.out.substr(at, list.out.find('\n', at) - at);
    const ProcessResult info = run_process({"/usr/bin/dpkg-deb", "-I", deb}, {}, out);
    EXPECT_TRUE(has(info.out, "libopenxr-loader1")) << "Depends: " << info.out;
    // Maintainer scripts, if any, only refresh the linker cache (CPack adds ldconfig): nothing
    // else is made on install, so removal leaves nothing behind.
    ASSERT_EQ(run_process({"/usr/bin/dpkg-deb", "-e", deb, out + "/control"}, {}, out).exit_code, 0);
    for (const char* script : {"preinst", "postinst", "prerm", "postrm"}) {
        const std::string path = out + "/control/" + script;
        if (!exists(path)) continue;
        std::istringstream lines(read_text(path));
        for (std::string line; std::getline(lines, line);) {
            const bool allowed = line.empty() || line[0] == '#' || line == "set -e" || line == "fi" || line == "\tldconfig" ||
                                 line.rfind("if [ \"$1\" = ", 0) == 0;
            EXPECT_TRUE(allowed) << script << " does more than ldconfig: " << line;
        }
    }

    const std::string root = out + "/root";
    ASSERT_EQ(run_process({"/usr/bin/dpkg-deb", "-x", deb, root}, {}, out).exit_code, 0);
    // The installed command's doctor finds the installed layer, its config and the shipped model.
    const std::string empty = make_temp_dir("package-empty");
    const ProcessResult doctor = run_process(
        {root + "/usr/bin/intentbody", "doctor"},
        {{"HOME", empty}, {"XDG_CONFIG_HOME", empty}, {"XDG_CONFIG_DIRS", empty}, {"XDG_DATA_HOME", empty},
         {"XDG_DATA_DIRS", root + "/usr/share"}, {"XR_RUNTIME_JSON", build_dir() + "/tests/mock_runtime/mock_runtime.json"}},
        out);
    EXPECT_EQ(doctor.exit_code, 0) << doctor.out << doctor.err;
    EXPECT_TRUE(has(doctor.out, "config    ok       " + root + "/usr/lib/intentbody.json")) << doctor.out;
    EXPECT_TRUE(has(doctor.out, "/share/intentbody/models/seated-intent.safetensors")) << doctor.out;
    if (!exists("/usr/bin/hello_xr")) GTEST_SKIP() << "hello_xr not installed (Debian libopenxr-utils): the package was checked, not run";
    const std::string icd = lavapipe_icd();
    if (icd.empty()) GTEST_SKIP() << "Mesa's lavapipe Vulkan driver is not installed (Debian mesa-vulkan-drivers)";
    AppRun run;
    run.mock_config = R"({"paced": false, "exit_after_frames": 120})";
    // The installed layer only: its manifest in root/usr/share, its config beside it, no INTENTBODY_CONFIG.
    run.env = {{"XDG_DATA_DIRS", root + "/usr/share"}, {"INTENTBODY_CONFIG", ""}, {"VK_ICD_FILENAMES", icd}, {"VK_DRIVER_FILES", icd}};
    const AppResult r = run_app(run, "package-helloxr", {"/usr/bin/hello_xr", "-g", "Vulkan2"});
    ASSERT_EQ(r.process.exit_code, 0) << r.process.out.substr(0, 3000) << r.process.err.substr(0, 3000);
    EXPECT_TRUE(has(r.process.err, "[intentbody] info: active in 'HelloXR'")) << r.process.err;
    EXPECT_TRUE(has(r.process.err, "config " + root + "/usr/lib/intentbody.json")) << r.process.err;
    EXPECT_TRUE(has(r.process.err, "model=" + root + "/usr/lib/../share/intentbody/models/seated-intent.safetensors") ||
                has(r.process.err, "model=" + root + "/usr/share/intentbody/models/seated-intent.safetensors"))
        << r.process.err;
}
