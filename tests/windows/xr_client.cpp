// intentbody-xr-client: the Windows check's OpenXR app (scripts/check-wine), built for Linux too so
// both sides of the comparison are the same program. A headless session (the demo client's,
// tools/demo_client/headless_client.cpp) that enables XR_FB_body_tracking + the full-body joint
// set, locates the joints in STAGE every frame and writes them to CSV. On Linux it links the
// Khronos loader; on Windows it links loader_role.cpp: the loader's role played from the registry,
// or with --khronos-loader a Khronos openxr_loader.dll.
//
//   intentbody-xr-client --joints OUT.csv [--frames N] [--record REC.csv]
//       [--config CONFIG.json --model M [--mode MODE] [--log-file LOG]]
//       [--expect body|none] [--thread-names] [--khronos-loader openxr_loader.dll]
// --config writes a layer config there and points INTENTBODY_CONFIG at it; without it the layer
// finds its own (on Windows beside its DLL). Run with INTENTBODY_DETERMINISTIC=1 (the layer's
// config key "deterministic": each locate waits for the worker to have read the input so far) and
// with the first frame waiting for the body to be active (the model loaded), the located joints are
// a function of the replayed recording alone, the same run after run and OS after OS. --expect none: the layer must be off
// (no body-tracking extension, no recording written). --thread-names (Windows): the layer's
// worker and recorder threads must carry their names (SetThreadDescription).
// Every path is UTF-8 (on Windows the wide command line converted).
#include <openxr/openxr.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "body_tracking_client.h"
#include "estimator/file_path.h"
#include "headless_client.h"

#if defined(_WIN32)
#include <windows.h>
#include <tlhelp32.h>

#include "loader_role.h"
#endif

namespace {

struct Options {
    int frames = 600;
    std::string joints, record, config, model, mode, log_file, expect = "body", khronos;
    bool thread_names = false;
};

void set_env(const std::string& name, const std::string& value) {
#if defined(_WIN32)
    auto wide = [](const std::string& s) { return intentbody::path_from_utf8(s).wstring(); };
    SetEnvironmentVariableW(wide(name).c_str(), wide(value).c_str());
#else
    setenv(name.c_str(), value.c_str(), 1);
#endif
}

#if defined(_WIN32)
// The names of this process's threads (GetThreadDescription, looked up as the layer looks up its
// setter: it is not on every Windows).
std::vector<std::string> thread_names() {
    std::vector<std::string> out;
    using GetFn = HRESULT(WINAPI*)(HANDLE, PWSTR*);
    const auto get = reinterpret_cast<GetFn>(
        reinterpret_cast<void*>(GetProcAddress(GetModuleHandleW(L"kernel32.dll"), "GetThreadDescription")));
    if (!get) return out;
    const HANDLE snap = CreateToolhelp32Snapshot(TH32CS_SNAPTHREAD, 0);
    if (snap == INVALID_HANDLE_VALUE) return out;
    THREADENTRY32 te{};
    te.dwSize = sizeof te;
    for (BOOL ok = Thread32First(snap, &te); ok; ok = Thread32Next(snap, &te)) {
        if (te.th32OwnerProcessID != GetCurrentProcessId()) continue;
        const HANDLE t = OpenThread(THREAD_QUERY_LIMITED_INFORMATION, FALSE, te.th32ThreadID);
        if (!t) continue;
        PWSTR name = nullptr;
        if (SUCCEEDED(get(t, &name)) && name) {
            if (*name) out.push_back(intentbody::path_to_utf8(std::filesystem::path(name)));
            LocalFree(name);
        }
        CloseHandle(t);
    }
    CloseHandle(snap);
    return out;
}
#endif

struct Frame {
    bool active = false;
    std::vector<XrBodyJointLocationFB> joints;
};

int run(const Options& o) {
    if (!o.config.empty()) {
        std::FILE* f = intentbody::open_file(o.config, "wb");
        if (!f) {
            std::fprintf(stderr, "xr-client: cannot write the config %s\n", o.config.c_str());
            return 1;
        }
        auto quoted = [](std::string s) {  // JSON string body: backslashes (Windows paths) and quotes
            std::string q;
            for (char c : s) q += (c == '\\' || c == '"') ? std::string("\\") + c : std::string(1, c);
            return q;
        };
        std::fprintf(f, "{\n  \"model\": \"%s\",\n  \"mode\": \"%s\",\n  \"log_level\": \"info\"", quoted(o.model).c_str(),
                     o.mode.empty() ? "seated-intent" : o.mode.c_str());
        if (!o.log_file.empty()) std::fprintf(f, ",\n  \"log_file\": \"%s\"", quoted(o.log_file).c_str());
        std::fprintf(f, "\n}\n");
        std::fclose(f);
        set_env("INTENTBODY_CONFIG", o.config);
    }
    if (!o.record.empty()) set_env("INTENTBODY_RECORD", o.record);
#if defined(_WIN32)
    std::string error;
    if (!loader_role::init({o.khronos}, &error)) {
        std::fprintf(stderr, "xr-client: %s\n", error.c_str());
        return 1;
    }
#endif
    const bool offered = body_client::instance_extension_offered(XR_FB_BODY_TRACKING_EXTENSION_NAME);
#if defined(_WIN32)
    for (const std::string& line : loader_role::report()) std::printf("xr-client: loader role: %s\n", line.c_str());
    std::printf("xr-client: loader: %s\n", o.khronos.empty() ? "the loader role (tests/windows/loader_role.cpp)" : o.khronos.c_str());
#endif
    std::printf("xr-client: XR_FB_body_tracking %s\n", offered ? "offered" : "not offered");
    if (o.expect == "body" && !offered) {
        std::fprintf(stderr, "xr-client: FAIL: XR_FB_body_tracking is not offered: the IntentBody layer is not in the chain\n");
        return 2;
    }
    if (o.expect == "none" && offered) {
        std::fprintf(stderr, "xr-client: FAIL: XR_FB_body_tracking is offered although the layer should be off\n");
        return 2;
    }
    const bool full_body = offered && body_client::instance_extension_offered(XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME);
    const uint32_t joint_count = full_body ? uint32_t(XR_FULL_BODY_JOINT_COUNT_META) : uint32_t(XR_BODY_JOINT_COUNT_FB);

    demo::ClientOptions opt;
    opt.frames = o.frames;
    if (offered) opt.extensions.push_back(XR_FB_BODY_TRACKING_EXTENSION_NAME);
    if (full_body) opt.extensions.push_back(XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME);
    body_client::BodyTrackingFns fns;
    XrSpace stage = XR_NULL_HANDLE;
    XrBodyTrackerFB tracker = XR_NULL_HANDLE;
    std::vector<Frame> frames;
    std::vector<std::string> names;
    int failures = 0;
    opt.on_session_begin = [&](XrInstance instance, XrSession session) {
        if (!offered) return;
        if (XR_FAILED(fns.load_fb(instance))) return;
        XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
        rs.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
        rs.poseInReferenceSpace.orientation.w = 1.f;
        if (XR_FAILED(xrCreateReferenceSpace(session, &rs, &stage))) return;
        XrBodyTrackerCreateInfoFB ci{XR_TYPE_BODY_TRACKER_CREATE_INFO_FB};
        ci.bodyJointSet = full_body ? XR_BODY_JOINT_SET_FULL_BODY_META : XR_BODY_JOINT_SET_DEFAULT_FB;
        if (XR_FAILED(fns.create_fb(session, &ci, &tracker))) tracker = XR_NULL_HANDLE;
    };
    opt.on_frame = [&](XrTime time) {
#if defined(_WIN32)
        if (frames.size() == 30) names = thread_names();
#endif
        if (tracker == XR_NULL_HANDLE) {
            frames.emplace_back();
            return;
        }
        body_client::FBJoints l(joint_count, stage, time);
        if (XR_FAILED(l.locate(fns.locate_fb, tracker))) {
            ++failures;
            frames.emplace_back();
            return;
        }
        // The first frame waits (up to 10 s) for the layer's model to load, so that the body is
        // active from the first frame on, whatever the load took.
        for (int waited = 0; frames.empty() && l.out.isActive != XR_TRUE && waited < 1000; ++waited) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            if (XR_FAILED(l.locate(fns.locate_fb, tracker))) break;
        }
        frames.push_back({l.out.isActive == XR_TRUE, std::move(l.joints)});
    };
    opt.on_session_end = [&] {
        if (tracker != XR_NULL_HANDLE) fns.destroy_fb(tracker);
        if (stage != XR_NULL_HANDLE) xrDestroySpace(stage);
        tracker = XR_NULL_HANDLE;
        stage = XR_NULL_HANDLE;
    };
    const demo::ClientResult r = demo::run_headless_client(opt);
    if (!r.ok) {
        std::fprintf(stderr, "xr-client: FAIL: %s\n", r.error.c_str());
        return 1;
    }
    int active = 0;
    for (const Frame& f : frames) active += f.active ? 1 : 0;
    std::printf("xr-client: %d frames on '%s', %d with an active body, %d failed locate calls\n", r.frames,
                r.runtime_name.c_str(), active, failures);
    if (!o.joints.empty()) {
        std::FILE* f = intentbody::open_file(o.joints, "wb");
        if (!f) {
            std::fprintf(stderr, "xr-client: cannot write %s\n", o.joints.c_str());
            return 1;
        }
        std::fprintf(f, "frame,active,joint,px,py,pz\n");
        for (size_t k = 0; k < frames.size(); ++k)
            for (size_t j = 0; j < frames[k].joints.size(); ++j) {
                const XrVector3f& p = frames[k].joints[j].pose.position;
                std::fprintf(f, "%zu,%d,%zu,%.6f,%.6f,%.6f\n", k, frames[k].active ? 1 : 0, j, double(p.x), double(p.y),
                             double(p.z));
            }
        std::fclose(f);
        std::printf("xr-client: located joints: %s\n", o.joints.c_str());
    }
    int status = 0;
    if (o.expect == "body" && (failures > 0 || active < r.frames * 9 / 10)) {
        std::fprintf(stderr, "xr-client: FAIL: expected an active body in at least 90%% of the frames\n");
        status = 3;
    }
    if (o.expect == "none" && !o.record.empty()) {
        if (std::FILE* f = intentbody::open_file(o.record, "rb")) {
            std::fclose(f);
            std::fprintf(stderr, "xr-client: FAIL: the layer is off but %s was recorded\n", o.record.c_str());
            status = 3;
        }
    }
#if defined(_WIN32)
    if (o.thread_names) {
        std::string seen;
        bool estimator = false, recorder = false;
        for (const std::string& n : names) {
            seen += (seen.empty() ? "" : ", ") + n;
            estimator = estimator || n == "ib-estimator";
            recorder = recorder || n == "ib-recorder";
        }
        std::printf("xr-client: named threads: %s\n", seen.empty() ? "(none)" : seen.c_str());
        if (!estimator || (!o.record.empty() && !recorder)) {
            std::fprintf(stderr, "xr-client: FAIL: the layer's threads ib-estimator%s are not named\n",
                         o.record.empty() ? "" : " and ib-recorder");
            status = 3;
        }
    }
#endif
    return status;
}

int usage() {
    std::fprintf(stderr,
                 "usage: intentbody-xr-client --joints OUT.csv [--frames N] [--record REC.csv]\n"
                 "       [--config CONFIG.json --model M [--mode MODE] [--log-file LOG]] [--expect body|none]\n"
                 "       [--thread-names] [--khronos-loader openxr_loader.dll]\n");
    return 64;
}

int main_utf8(const std::vector<std::string>& args) {
    Options o;
    for (size_t i = 1; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool has_value = i + 1 < args.size();
        if (a == "--thread-names") o.thread_names = true;
        else if (!has_value) return usage();
        else if (a == "--frames") o.frames = std::atoi(args[++i].c_str());
        else if (a == "--joints") o.joints = args[++i];
        else if (a == "--record") o.record = args[++i];
        else if (a == "--config") o.config = args[++i];
        else if (a == "--model") o.model = args[++i];
        else if (a == "--mode") o.mode = args[++i];
        else if (a == "--log-file") o.log_file = args[++i];
        else if (a == "--expect") o.expect = args[++i];
        else if (a == "--khronos-loader") o.khronos = args[++i];
        else return usage();
    }
    if ((o.expect != "body" && o.expect != "none") || o.frames <= 0 || (!o.config.empty() && o.model.empty())) return usage();
#if !defined(_WIN32)
    if (!o.khronos.empty() || o.thread_names) {
        std::fprintf(stderr, "xr-client: --khronos-loader and --thread-names are for the Windows build\n");
        return 64;
    }
#endif
    return run(o);
}

}  // namespace

#if defined(_WIN32)
int wmain(int argc, wchar_t** argv) {
    std::vector<std::string> args;
    for (int i = 0; i < argc; ++i) args.push_back(intentbody::path_to_utf8(std::filesystem::path(argv[i])));
    return main_utf8(args);
}
#else
int main(int argc, char** argv) { return main_utf8(std::vector<std::string>(argv, argv + argc)); }
#endif
