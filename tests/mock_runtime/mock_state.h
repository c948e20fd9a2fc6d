// The mock runtime's objects. Handles handed to the app are pointers to these structs; each
// starts with a tag, and every handle is checked against the set of live objects before use, so
// a stale or foreign handle gives XR_ERROR_HANDLE_INVALID instead of a crash.
#pragma once
#include <openxr/openxr.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "mock_config.h"
#include "mock_script.h"

namespace mock {

enum class Tag : uint32_t {
    Instance = 0x4d494e53,
    Session = 0x4d534553,
    Space = 0x4d535043,
    ActionSet = 0x4d415354,
    Action = 0x4d414354,
    Swapchain = 0x4d535743,
    BodyTracker = 0x4d42544b,
};

struct Object {
    explicit Object(Tag t) : tag(t) {}
    virtual ~Object() = default;
    Tag tag;
};

struct Instance;
struct Session;
struct ActionSet;

struct Action : Object {
    Action() : Object(Tag::Action) {}
    ActionSet* set = nullptr;
    std::string name;
    XrActionType type = XR_ACTION_TYPE_BOOLEAN_INPUT;
    std::vector<XrPath> subactions;
};

struct ActionSet : Object {
    ActionSet() : Object(Tag::ActionSet) {}
    Instance* instance = nullptr;
    std::string name;
    uint32_t priority = 0;
    bool attached = false;  // immutable once attached to any session
    std::vector<Action*> actions;
};

enum class SpaceKind { Reference, Action };
struct Space : Object {
    Space() : Object(Tag::Space) {}
    Session* session = nullptr;
    SpaceKind kind = SpaceKind::Reference;
    XrReferenceSpaceType ref = XR_REFERENCE_SPACE_TYPE_LOCAL;
    Action* action = nullptr;
    XrPath subaction = XR_NULL_PATH;
    XrPosef offset{{0, 0, 0, 1}, {0, 0, 0}};
};

struct Swapchain;  // graphics (mock_graphics_*.cpp)

// One (action, subaction path) state, updated at xrSyncActions.
struct ActionValue {
    bool active = false;
    float value = 0;   // boolean: 0/1
    float x = 0, y = 0;
    bool changed = false;
    XrTime last_change = 0;
};

struct Session : Object {
    Session() : Object(Tag::Session) {}
    Instance* instance = nullptr;
    XrSessionState state = XR_SESSION_STATE_UNKNOWN;
    bool headless = false;
    bool running = false;  // between xrBeginSession and xrEndSession
    bool exit_requested = false;
    std::vector<ActionSet*> attached_sets;
    XrPath profile = XR_NULL_PATH;  // the current interaction profile (both hands)
    std::map<std::pair<Action*, XrPath>, ActionValue> values;  // key subaction XR_NULL_PATH = any
    // Frame loop.
    int64_t frame_period_ns = 11111111;
    XrTime first_display_time = 0;  // script t = 0
    XrTime next_display_time = 0;
    int64_t wall_origin_ns = 0;
    uint64_t frames_waited = 0, frames_begun = 0, frames_ended = 0;
    bool frame_waited = false, frame_begun = false;
    XrTime last_predicted = 0;
    bool lost = false;  // fault session_loss: its calls return XR_ERROR_SESSION_LOST
    std::set<Space*> spaces;
    std::set<Swapchain*> swapchains;
    void* graphics = nullptr;  // graphics binding state (owned by the graphics file)
};

struct Binding {
    Action* action;
    XrPath path;  // full input path, e.g. /user/hand/left/input/grip/pose
};

struct Instance : Object {
    Instance() : Object(Tag::Instance) {}
    Config config;
    Script script;
    std::vector<std::string> extensions;  // enabled
    std::string app_name;
    std::deque<std::vector<uint8_t>> events;  // XrEventDataBuffer payloads
    std::vector<std::string> paths{""};       // XrPath n -> string (0 = XR_NULL_PATH)
    std::map<std::string, XrPath> path_ids;
    std::vector<ActionSet*> action_sets;
    std::map<XrPath, std::vector<Binding>> suggested;  // profile -> bindings (latest call wins)
    std::vector<XrPath> suggestion_order;                // profiles in order of first suggestion
    bool any_attached = false;
    Session* session = nullptr;  // one at a time
    bool system_got = false;
    bool graphics_requirements_called = false;  // xrGetVulkanGraphicsRequirements*KHR before xrCreateSession
    void* graphics_device = nullptr;            // the VkPhysicalDevice the runtime named
    uint64_t frames = 0;  // xrWaitFrame calls answered over all its sessions: the clock of config "faults"
    bool has(const char* ext) const;
};

// ---- shared helpers (mock_runtime.cpp) ----
std::recursive_mutex& big_lock();
void register_object(Object* o);
void unregister_object(Object* o);
bool is_live(const void* p, Tag tag);
template <typename T, typename H>
T* get(H handle, Tag tag) {
    void* p = reinterpret_cast<void*>(handle);
    return is_live(p, tag) ? static_cast<T*>(reinterpret_cast<Object*>(p)) : nullptr;
}
// Logs a rejected call ("[mock-runtime] xrFoo -> XR_ERROR_BAR: why") and returns `r`.
XrResult reject(const char* fn, XrResult r, const std::string& why);
void log_info(const std::string& line);
// One line to the trace file (config "trace"), if any: what the app located and submitted.
void trace(const std::string& line);
const char* result_name(XrResult r);
XrPath intern_path(Instance& inst, const std::string& s);
const std::string* path_string(const Instance& inst, XrPath p);
void push_event_state(Session& s, XrSessionState state);
void push_event_raw(Instance& inst, const void* event, size_t size);
int64_t now_ns();

// Injected faults (config "faults"): the one place that decides whether `kind` covers the
// instance's current frame.
bool fault_active(const Instance& inst, FaultKind kind);
// At each xrWaitFrame, after counting it: one log line where a fault starts and where it ends.
void log_fault_changes(const Instance& inst);

// Script-time poses in the mock's world (= STAGE, floor at y = 0).
intentbody::TrackingSample world_sample(const Session& s, XrTime time);

// Graphics hooks (mock_graphics_*.cpp). Returns XR_SUCCESS and sets *out_handled when the create
// info chain carries a binding this mock supports.
XrResult graphics_bind_session(Session& s, const XrSessionCreateInfo* info, bool* out_handled);
void graphics_unbind_session(Session& s);
XrResult graphics_check_end_frame(Session& s, const XrFrameEndInfo* info);
void graphics_release_swapchain(Swapchain* sc);

}  // namespace mock
