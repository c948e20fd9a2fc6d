// A small headless OpenXR app used by the layer's integration tests: it goes through the real
// loader, runs a session for a number of frames with its own actions, and prints everything it
// observes (action states, poses, enumerations, frame times) to a text file. The tests run it
// with and without the layer and compare, and compare the layer's recording with the script.
//
//   intentbody_test_app --out FILE [--frames N] [--profiles simple,touch,...|none]
//       [--suggest-twice] [--sync all|subset|never] [--sessions N] [--instances N]
//       [--space local|stage] [--extensions A,B] [--late-action-spaces]
#include <openxr/openxr.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Options {
    std::string out;
    int frames = 300;
    std::vector<std::string> profiles = {"simple"};
    bool suggest_twice = false;
    std::string sync = "all";
    int sessions = 1;
    int instances = 1;
    std::string space = "stage";
    std::vector<std::string> extensions;
};

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) v.push_back(item);
    return v;
}

std::FILE* g_out = nullptr;
#define CHECK(call)                                                                                 \
    do {                                                                                            \
        XrResult r_ = (call);                                                                       \
        if (XR_FAILED(r_)) {                                                                        \
            std::fprintf(stderr, "test_app: %s failed: %d (line %d)\n", #call, int(r_), __LINE__); \
            std::fprintf(g_out, "FAILED %s %d\n", #call, int(r_));                                   \
            std::exit(2);                                                                           \
        }                                                                                           \
    } while (0)

const std::map<std::string, std::string> kProfiles = {
    {"simple", "/interaction_profiles/khr/simple_controller"},
    {"touch", "/interaction_profiles/oculus/touch_controller"},
    {"index", "/interaction_profiles/valve/index_controller"},
    {"vive", "/interaction_profiles/htc/vive_controller"},
    {"wmr", "/interaction_profiles/microsoft/motion_controller"},
    {"hp", "/interaction_profiles/hp/mixed_reality_controller"},
};
// The "grab" input of each profile.
const std::map<std::string, std::string> kGrab = {
    {"simple", "input/select/click"}, {"touch", "input/squeeze/value"}, {"index", "input/squeeze/value"},
    {"vive", "input/squeeze/click"},  {"wmr", "input/squeeze/click"},   {"hp", "input/squeeze/value"},
};

struct App {
    Options opt;
    XrInstance instance = XR_NULL_HANDLE;
    XrSystemId system = XR_NULL_SYSTEM_ID;
    XrActionSet gameplay = XR_NULL_HANDLE, menu = XR_NULL_HANDLE;
    XrAction grab = XR_NULL_HANDLE, hand_pose = XR_NULL_HANDLE, aim_pose = XR_NULL_HANDLE, menu_click = XR_NULL_HANDLE;
    XrPath hands[2] = {XR_NULL_PATH, XR_NULL_PATH};
    bool has_actions = true;

    XrPath path(const std::string& s) {
        XrPath p;
        CHECK(xrStringToPath(instance, s.c_str(), &p));
        return p;
    }

    void create_instance() {
        std::vector<const char*> exts = {XR_MND_HEADLESS_EXTENSION_NAME};
        for (const auto& e : opt.extensions) exts.push_back(e.c_str());
        XrInstanceCreateInfo ci{XR_TYPE_INSTANCE_CREATE_INFO};
        std::strcpy(ci.applicationInfo.applicationName, "intentbody_test_app");
        ci.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
        ci.enabledExtensionCount = uint32_t(exts.size());
        ci.enabledExtensionNames = exts.data();
        CHECK(xrCreateInstance(&ci, &instance));
        XrSystemGetInfo gi{XR_TYPE_SYSTEM_GET_INFO};
        gi.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
        CHECK(xrGetSystem(instance, &gi, &system));
        XrSystemProperties sp{XR_TYPE_SYSTEM_PROPERTIES};
        // With XR_FB_body_tracking enabled, ask for its properties struct too (not in the 1.0.20 headers).
        struct BodyTrackingProps {
            XrStructureType type;
            void* next;
            XrBool32 supportsBodyTracking;
        } body{XrStructureType(1000076004), nullptr, XR_FALSE};
        for (const auto& e : opt.extensions)
            if (e == "XR_FB_body_tracking") sp.next = &body;
        CHECK(xrGetSystemProperties(instance, system, &sp));
        if (sp.next) std::fprintf(g_out, "body_tracking_supported %u\n", body.supportsBodyTracking);
        std::fprintf(g_out, "system %s tracking %u %u\n", sp.systemName, sp.trackingProperties.orientationTracking,
                     sp.trackingProperties.positionTracking);
    }

    void print_enumerations() {
        uint32_t n = 0;
        CHECK(xrEnumerateInstanceExtensionProperties(nullptr, 0, &n, nullptr));
        std::vector<XrExtensionProperties> props(n, {XR_TYPE_EXTENSION_PROPERTIES});
        CHECK(xrEnumerateInstanceExtensionProperties(nullptr, n, &n, props.data()));
        for (const auto& p : props) std::fprintf(g_out, "ext %s %u\n", p.extensionName, p.extensionVersion);
        CHECK(xrEnumerateViewConfigurations(instance, system, 0, &n, nullptr));
        std::vector<XrViewConfigurationType> vcs(n);
        CHECK(xrEnumerateViewConfigurations(instance, system, n, &n, vcs.data()));
        for (auto v : vcs) std::fprintf(g_out, "viewconfig %d\n", int(v));
    }

    void create_actions() {
        has_actions = !(opt.profiles.size() == 1 && opt.profiles[0] == "none");
        if (!has_actions) return;
        hands[0] = path("/user/hand/left");
        hands[1] = path("/user/hand/right");
        XrActionSetCreateInfo si{XR_TYPE_ACTION_SET_CREATE_INFO};
        std::strcpy(si.actionSetName, "gameplay");
        std::strcpy(si.localizedActionSetName, "Gameplay");
        CHECK(xrCreateActionSet(instance, &si, &gameplay));
        std::strcpy(si.actionSetName, "menu");
        std::strcpy(si.localizedActionSetName, "Menu");
        CHECK(xrCreateActionSet(instance, &si, &menu));
        auto make = [&](XrActionSet set, const char* name, XrActionType type, XrAction* out) {
            XrActionCreateInfo ai{XR_TYPE_ACTION_CREATE_INFO};
            ai.actionType = type;
            std::strcpy(ai.actionName, name);
            std::strcpy(ai.localizedActionName, name);
            ai.countSubactionPaths = 2;
            ai.subactionPaths = hands;
            CHECK(xrCreateAction(set, &ai, out));
        };
        make(gameplay, "grab", XR_ACTION_TYPE_FLOAT_INPUT, &grab);
        make(gameplay, "hand_pose", XR_ACTION_TYPE_POSE_INPUT, &hand_pose);
        make(gameplay, "aim_pose", XR_ACTION_TYPE_POSE_INPUT, &aim_pose);
        make(menu, "menu_click", XR_ACTION_TYPE_BOOLEAN_INPUT, &menu_click);
        for (size_t k = 0; k < opt.profiles.size(); ++k) {
            const std::string& name = opt.profiles[k];
            std::vector<XrActionSuggestedBinding> b;
            for (const char* hand : {"left", "right"}) {
                const std::string h = std::string("/user/hand/") + hand + "/";
                b.push_back({grab, path(h + kGrab.at(name))});
                b.push_back({hand_pose, path(h + "input/grip/pose")});
                b.push_back({aim_pose, path(h + "input/aim/pose")});
            }
            b.push_back({menu_click, path("/user/hand/left/input/menu/click")});
            XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
            sb.interactionProfile = path(kProfiles.at(name));
            if (opt.suggest_twice && k == 0) {  // a first, partial suggestion that the second replaces
                sb.countSuggestedBindings = 1;
                sb.suggestedBindings = b.data();
                CHECK(xrSuggestInteractionProfileBindings(instance, &sb));
            }
            sb.countSuggestedBindings = uint32_t(b.size());
            sb.suggestedBindings = b.data();
            CHECK(xrSuggestInteractionProfileBindings(instance, &sb));
        }
    }

    void run_session(int session_index) {
        XrSessionCreateInfo ci{XR_TYPE_SESSION_CREATE_INFO};
        ci.systemId = system;
        XrSession session;
        CHECK(xrCreateSession(instance, &ci, &session));
        uint32_t n = 0;
        CHECK(xrEnumerateReferenceSpaces(session, 0, &n, nullptr));
        std::vector<XrReferenceSpaceType> types(n);
        CHECK(xrEnumerateReferenceSpaces(session, n, &n, types.data()));
        for (auto t : types) std::fprintf(g_out, "refspace %d\n", int(t));
        XrReferenceSpaceCreateInfo rs{XR_TYPE_REFERENCE_SPACE_CREATE_INFO};
        rs.referenceSpaceType = opt.space == "local" ? XR_REFERENCE_SPACE_TYPE_LOCAL : XR_REFERENCE_SPACE_TYPE_STAGE;
        rs.poseInReferenceSpace = {{0, 0, 0, 1}, {0.1f, 0, 0.2f}};  // an offset the layer does not use
        XrSpace app_space;
        CHECK(xrCreateReferenceSpace(session, &rs, &app_space));
        XrSpace hand_space[2] = {}, aim_space[2] = {};
        if (has_actions) {
            for (int h = 0; h < 2; ++h) {
                XrActionSpaceCreateInfo as{XR_TYPE_ACTION_SPACE_CREATE_INFO};
                as.action = hand_pose;
                as.subactionPath = hands[h];
                as.poseInActionSpace = {{0, 0, 0, 1}, {0, 0, 0}};
                CHECK(xrCreateActionSpace(session, &as, &hand_space[h]));
                as.action = aim_pose;
                CHECK(xrCreateActionSpace(session, &as, &aim_space[h]));
            }
            XrActionSet sets[2] = {gameplay, menu};
            XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
            ai.countActionSets = 2;
            ai.actionSets = sets;
            CHECK(xrAttachSessionActionSets(session, &ai));
        }
        bool running = false, exiting = false, exit_requested = false;
        int frame = 0;
        while (!exiting) {
            XrEventDataBuffer ev{XR_TYPE_EVENT_DATA_BUFFER};
            while (xrPollEvent(instance, &ev) == XR_SUCCESS) {
                if (ev.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
                    auto* e = reinterpret_cast<XrEventDataSessionStateChanged*>(&ev);
                    std::fprintf(g_out, "state %d\n", int(e->state));
                    if (e->state == XR_SESSION_STATE_READY) {
                        XrSessionBeginInfo bi{XR_TYPE_SESSION_BEGIN_INFO};
                        bi.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
                        CHECK(xrBeginSession(session, &bi));
                        running = true;
                    } else if (e->state == XR_SESSION_STATE_STOPPING) {
                        CHECK(xrEndSession(session));
                        running = false;
                    } else if (e->state == XR_SESSION_STATE_EXITING) {
                        exiting = true;
                    }
                } else if (ev.type == XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED && has_actions) {
                    XrInteractionProfileState ps{XR_TYPE_INTERACTION_PROFILE_STATE};
                    CHECK(xrGetCurrentInteractionProfile(session, hands[0], &ps));
                    char buf[XR_MAX_PATH_LENGTH] = "(none)";
                    uint32_t len = 0;
                    if (ps.interactionProfile != XR_NULL_PATH)
                        CHECK(xrPathToString(instance, ps.interactionProfile, sizeof buf, &len, buf));
                    std::fprintf(g_out, "profile %s\n", buf);
                }
                ev = {XR_TYPE_EVENT_DATA_BUFFER};
            }
            if (!running || exiting) continue;
            XrFrameState fs{XR_TYPE_FRAME_STATE};
            CHECK(xrWaitFrame(session, nullptr, &fs));
            CHECK(xrBeginFrame(session, nullptr));
            if (has_actions && opt.sync != "never") {
                XrActiveActionSet active[2] = {{gameplay, XR_NULL_PATH}, {menu, XR_NULL_PATH}};
                XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
                si.countActiveActionSets = opt.sync == "subset" ? 1 : 2;
                si.activeActionSets = active;
                const XrResult r = xrSyncActions(session, &si);
                if (XR_FAILED(r)) {
                    std::fprintf(g_out, "FAILED xrSyncActions %d\n", int(r));
                    std::exit(2);
                }
            }
            if (frame < opt.frames) {
                std::fprintf(g_out, "frame %d session %d time %lld\n", frame, session_index, (long long)fs.predictedDisplayTime);
                if (has_actions) print_actions(session, fs.predictedDisplayTime, app_space, hand_space, aim_space);
            }
            XrFrameEndInfo fe{XR_TYPE_FRAME_END_INFO};
            fe.displayTime = fs.predictedDisplayTime;
            fe.environmentBlendMode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
            CHECK(xrEndFrame(session, &fe));
            if (++frame >= opt.frames && !exit_requested) {
                CHECK(xrRequestExitSession(session));
                exit_requested = true;
            }
        }
        CHECK(xrDestroySession(session));
    }

    void print_actions(XrSession session, XrTime t, XrSpace base, XrSpace hand_space[2], XrSpace aim_space[2]) {
        for (int h = 0; h < 2; ++h) {
            XrActionStateGetInfo gi{XR_TYPE_ACTION_STATE_GET_INFO};
            gi.action = grab;
            gi.subactionPath = hands[h];
            XrActionStateFloat f{XR_TYPE_ACTION_STATE_FLOAT};
            CHECK(xrGetActionStateFloat(session, &gi, &f));
            gi.action = hand_pose;
            XrActionStatePose p{XR_TYPE_ACTION_STATE_POSE};
            CHECK(xrGetActionStatePose(session, &gi, &p));
            std::fprintf(g_out, " hand %d grab %d %.6f %d %lld pose_active %d\n", h, f.isActive, f.currentState,
                         f.changedSinceLastSync, (long long)f.lastChangeTime, p.isActive);
            for (XrSpace sp : {hand_space[h], aim_space[h]}) {
                XrSpaceLocation loc{XR_TYPE_SPACE_LOCATION};
                CHECK(xrLocateSpace(sp, base, t, &loc));
                const XrPosef& q = loc.pose;
                std::fprintf(g_out, "  loc %llx %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", (unsigned long long)loc.locationFlags,
                             q.position.x, q.position.y, q.position.z, q.orientation.x, q.orientation.y, q.orientation.z,
                             q.orientation.w);
            }
        }
        XrActionStateGetInfo gi{XR_TYPE_ACTION_STATE_GET_INFO};
        gi.action = menu_click;
        XrActionStateBoolean b{XR_TYPE_ACTION_STATE_BOOLEAN};
        CHECK(xrGetActionStateBoolean(session, &gi, &b));
        std::fprintf(g_out, " menu %d %d %d\n", b.isActive, b.currentState, b.changedSinceLastSync);
    }
};

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "test_app: %s needs a value\n", a.c_str());
                std::exit(64);
            }
            return argv[++i];
        };
        if (a == "--out") opt.out = next();
        else if (a == "--frames") opt.frames = std::atoi(next().c_str());
        else if (a == "--profiles") opt.profiles = split(next());
        else if (a == "--suggest-twice") opt.suggest_twice = true;
        else if (a == "--sync") opt.sync = next();
        else if (a == "--sessions") opt.sessions = std::atoi(next().c_str());
        else if (a == "--instances") opt.instances = std::atoi(next().c_str());
        else if (a == "--space") opt.space = next();
        else if (a == "--extensions") opt.extensions = split(next());
        else {
            std::fprintf(stderr, "test_app: unknown option %s\n", a.c_str());
            return 64;
        }
    }
    g_out = opt.out.empty() ? stdout : std::fopen(opt.out.c_str(), "w");
    if (!g_out) {
        std::fprintf(stderr, "test_app: cannot write %s\n", opt.out.c_str());
        return 64;
    }
    for (int k = 0; k < opt.instances; ++k) {
        App app;
        app.opt = opt;
        app.create_instance();
        if (k == 0) app.print_enumerations();
        app.create_actions();
        for (int s = 0; s < opt.sessions; ++s) app.run_session(s);
        CHECK(xrDestroyInstance(app.instance));
    }
    std::fprintf(g_out, "done\n");
    std::fclose(g_out);
    return 0;
}
