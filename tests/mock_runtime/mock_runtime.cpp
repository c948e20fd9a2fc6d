// The mock runtime's entry: negotiation, xrGetInstanceProcAddr, instance, system, paths, events.
// A strict runtime: every call checks structure types, handles and arguments and returns the
// spec's error code, logging each rejection. It knows nothing about the IntentBody layer.
#include <openxr/openxr_reflection.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "xr/loader_interfaces.h"
#include "mock_api.h"
#include "mock_state.h"

namespace mock {
namespace {

std::set<const void*>& live_objects() {
    static std::set<const void*> s;
    return s;
}
std::FILE* g_log_file = nullptr;
std::FILE* g_trace_file = nullptr;

struct ExtensionInfo {
    const char* name;
    uint32_t version;
};
// Extensions the mock implements; config "extensions" may advertise more (passthrough tests).
const ExtensionInfo kNativeExtensions[] = {
    {XR_MND_HEADLESS_EXTENSION_NAME, 2},
#ifdef MOCK_HAS_VULKAN
    {"XR_KHR_vulkan_enable", 8},
    {"XR_KHR_vulkan_enable2", 2},
#endif
};

Config g_boot_config;  // read at negotiation so extension enumeration can use it
std::vector<std::string> g_boot_errors;

}  // namespace

std::recursive_mutex& big_lock() {
    static std::recursive_mutex m;
    return m;
}
void register_object(Object* o) { live_objects().insert(o); }
void unregister_object(Object* o) { live_objects().erase(o); }
bool is_live(const void* p, Tag tag) {
    if (!p || !live_objects().count(p)) return false;
    return static_cast<const Object*>(p)->tag == tag;
}

const char* result_name(XrResult r) {
    switch (r) {
#define MOCK_RESULT_CASE(name, value) \
    case name: return #name;
        XR_LIST_ENUM_XrResult(MOCK_RESULT_CASE)
#undef MOCK_RESULT_CASE
        default: return "XR_RESULT_?";
    }
}

void log_info(const std::string& line) {
    std::fprintf(stderr, "[mock-runtime] %s\n", line.c_str());
    if (g_log_file) {
        std::fprintf(g_log_file, "[mock-runtime] %s\n", line.c_str());
        std::fflush(g_log_file);
    }
}

void trace(const std::string& line) {
    if (!g_trace_file) return;
    std::fprintf(g_trace_file, "%s\n", line.c_str());
}

XrResult reject(const char* fn, XrResult r, const std::string& why) {
    log_info(std::string("rejected ") + fn + " -> " + result_name(r) + ": " + why);
    return r;
}

int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

bool fault_active(const Instance& inst, FaultKind kind) {
    const long frame = long(inst.frames);
    for (const Fault& f : inst.config.faults)
        if (f.kind == kind && frame >= f.from_frame && frame - f.from_frame < f.frames) return true;
    return false;
}

void log_fault_changes(const Instance& inst) {
    const long frame = long(inst.frames);
    for (const Fault& f : inst.config.faults) {
        if (frame == f.from_frame) log_info(std::string("fault ") + fault_name(f.kind) + " starts at frame " + std::to_string(frame));
        if (f.kind != FaultKind::kInstanceLost && frame - f.from_frame == f.frames)
            log_info(std::string("fault ") + fault_name(f.kind) + " ends at frame " + std::to_string(frame));
    }
}

bool Instance::has(const char* ext) const {
    for (const auto& e : extensions)
        if (e == ext) return true;
    return false;
}

static bool valid_path_string(const std::string& s) {
    if (s.size() < 2 || s[0] != '/' || s.back() == '/' || s.size() >= XR_MAX_PATH_LENGTH) return false;
    char prev = 0;
    for (char c : s) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.' || c == '/';
        if (!ok || (c == '/' && prev == '/')) return false;
        prev = c;
    }
    return s.find("/./") == std::string::npos && s.find("/../") == std::string::npos;
}

XrPath intern_path(Instance& inst, const std::string& s) {
    auto it = inst.path_ids.find(s);
    if (it != inst.path_ids.end()) return it->second;
    const XrPath id = inst.paths.size();
    inst.paths.push_back(s);
    inst.path_ids[s] = id;
    return id;
}

const std::string* path_string(const Instance& inst, XrPath p) {
    if (p == XR_NULL_PATH || p >= inst.paths.size()) return nullptr;
    return &inst.paths[p];
}

void push_event_raw(Instance& inst, const void* event, size_t size) {
    std::vector<uint8_t> bytes(sizeof(XrEventDataBuffer), 0);
    std::memcpy(bytes.data(), event, std::min(size, bytes.size()));
    inst.events.push_back(std::move(bytes));
}

void push_event_state(Session& s, XrSessionState state) {
    s.state = state;
    XrEventDataSessionStateChanged e{XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED};
    e.session = reinterpret_cast<XrSession>(&s);
    e.state = state;
    e.time = s.last_predicted ? s.last_predicted : now_ns();
    push_event_raw(*s.instance, &e, sizeof e);
}

// ---------------------------------------------------------------- instance
XrResult XRAPI_CALL mock_xrEnumerateInstanceExtensionProperties(const char* layerName, uint32_t capacity,
                                                               uint32_t* count, XrExtensionProperties* props) {
    if (layerName) return reject(__func__, XR_ERROR_API_LAYER_NOT_PRESENT, "the runtime has no layers");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "propertyCountOutput is null");
    std::vector<ExtensionInfo> all(std::begin(kNativeExtensions), std::end(kNativeExtensions));
    for (const auto& e : g_boot_config.extensions) all.push_back({e.c_str(), 1});
    *count = static_cast<uint32_t>(all.size());
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < all.size()) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity too small");
    if (!props) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "properties is null with a capacity");
    for (size_t i = 0; i < all.size(); ++i) {
        if (props[i].type != XR_TYPE_EXTENSION_PROPERTIES)
            return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "properties[i].type is not XR_TYPE_EXTENSION_PROPERTIES");
        std::snprintf(props[i].extensionName, XR_MAX_EXTENSION_NAME_SIZE, "%s", all[i].name);
        props[i].extensionVersion = all[i].version;
    }
    return XR_SUCCESS;
}

static bool extension_known(const char* name) {
    for (const auto& e : kNativeExtensions)
        if (std::strcmp(e.name, name) == 0) return true;
    for (const auto& e : g_boot_config.extensions)
        if (e == name) return true;
    return false;
}

XrResult XRAPI_CALL mock_xrCreateInstance(const XrInstanceCreateInfo* info, XrInstance* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!info || !out) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null argument");
    if (info->type != XR_TYPE_INSTANCE_CREATE_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "wrong structure type");
    if (info->applicationInfo.applicationName[0] == '\0')
        return reject(__func__, XR_ERROR_NAME_INVALID, "applicationName is empty");
    if (XR_VERSION_MAJOR(info->applicationInfo.apiVersion) != 1)
        return reject(__func__, XR_ERROR_API_VERSION_UNSUPPORTED, "only OpenXR 1.x");
    auto inst = std::make_unique<Instance>();
    for (uint32_t i = 0; i < info->enabledExtensionCount; ++i) {
        const char* e = info->enabledExtensionNames[i];
        if (!extension_known(e)) return reject(__func__, XR_ERROR_EXTENSION_NOT_PRESENT, std::string("unknown extension ") + e);
        inst->extensions.emplace_back(e);
    }
    inst->config = g_boot_config;
    if (!inst->config.log.empty() && !g_log_file) g_log_file = std::fopen(inst->config.log.c_str(), "a");
    for (const auto& e : g_boot_errors) log_info("config: " + e);  // after opening the log: it gets them too
    if (!inst->config.trace.empty() && !g_trace_file) g_trace_file = std::fopen(inst->config.trace.c_str(), "a");
    try {
        inst->script.load(inst->config.script, inst->config.loop);
    } catch (const std::exception& e) {
        return reject(__func__, XR_ERROR_RUNTIME_FAILURE, std::string("tracking script: ") + e.what());
    }
    inst->app_name = info->applicationInfo.applicationName;
    register_object(inst.get());
    *out = reinterpret_cast<XrInstance>(inst.release());
    log_info("instance created for '" + std::string(info->applicationInfo.applicationName) + "'" +
             (g_boot_config.script.empty() ? " (procedural motion)" : " (script " + g_boot_config.script + ")"));
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroyInstance(XrInstance instance) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (inst->session) destroy_session_objects(*inst->session);
    for (ActionSet* set : inst->action_sets) destroy_action_set_objects(set);
    unregister_object(inst);
    delete inst;
    if (g_trace_file) std::fflush(g_trace_file);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetInstanceProperties(XrInstance instance, XrInstanceProperties* props) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!props || props->type != XR_TYPE_INSTANCE_PROPERTIES)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    props->runtimeVersion = XR_MAKE_VERSION(0, 1, 0);
    std::snprintf(props->runtimeName, XR_MAX_RUNTIME_NAME_SIZE, "IntentBody mock runtime");
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrPollEvent(XrInstance instance, XrEventDataBuffer* buffer) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!buffer || buffer->type != XR_TYPE_EVENT_DATA_BUFFER)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (inst->events.empty()) return XR_EVENT_UNAVAILABLE;
    std::memcpy(buffer, inst->events.front().data(), sizeof(XrEventDataBuffer));
    inst->events.pop_front();
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrResultToString(XrInstance instance, XrResult value, char buffer[XR_MAX_RESULT_STRING_SIZE]) {
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    const char* n = result_name(value);
    if (std::strcmp(n, "XR_RESULT_?") == 0)
        std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "%s_%d", value < 0 ? "XR_UNKNOWN_FAILURE" : "XR_UNKNOWN_SUCCESS", int(value));
    else
        std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "%s", n);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrStructureTypeToString(XrInstance instance, XrStructureType value,
                                                char buffer[XR_MAX_STRUCTURE_NAME_SIZE]) {
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    switch (value) {
#define MOCK_STRUCT_CASE(name, v) \
    case name: std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "%s", #name); return XR_SUCCESS;
        XR_LIST_ENUM_XrStructureType(MOCK_STRUCT_CASE)
#undef MOCK_STRUCT_CASE
        default: std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "XR_UNKNOWN_STRUCTURE_TYPE_%d", int(value)); return XR_SUCCESS;
    }
}

// ---------------------------------------------------------------- system
constexpr XrSystemId kSystemId = 1;

XrResult XRAPI_CALL mock_xrGetSystem(XrInstance instance, const XrSystemGetInfo* info, XrSystemId* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!info || !out || info->type != XR_TYPE_SYSTEM_GET_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (info->formFactor == XR_FORM_FACTOR_HANDHELD_DISPLAY) return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
    if (info->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "unknown form factor");
    inst->system_got = true;
    *out = kSystemId;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetSystemProperties(XrInstance instance, XrSystemId system, XrSystemProperties* props) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != kSystemId) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (!props || props->type != XR_TYPE_SYSTEM_PROPERTIES)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    for (auto* n = static_cast<XrBaseOutStructure*>(props->next); n; n = n->next) {
        // Properties structs of advertised extensions (XR_FB_body_tracking = 1000076004).
        if (n->type == kTypeSystemBodyTrackingPropertiesFB && inst->has("XR_FB_body_tracking")) {
            reinterpret_cast<SystemBodyTrackingPropertiesFB*>(n)->supportsBodyTracking = XR_TRUE;
            continue;
        }
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE,
                      "unknown structure type " + std::to_string(int(n->type)) + " in the next chain");
    }
    props->systemId = kSystemId;
    props->vendorId = 0x1B0D;
    std::snprintf(props->systemName, XR_MAX_SYSTEM_NAME_SIZE, "IntentBody mock HMD");
    props->graphicsProperties = {2, 2048, 2048};
    props->graphicsProperties.maxLayerCount = 16;
    props->trackingProperties = {XR_TRUE, XR_TRUE};
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateEnvironmentBlendModes(XrInstance instance, XrSystemId system,
                                                         XrViewConfigurationType vc, uint32_t capacity, uint32_t* count,
                                                         XrEnvironmentBlendMode* modes) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != kSystemId) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (vc != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
        return reject(__func__, XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "only PRIMARY_STEREO");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = 1;
    if (capacity == 0) return XR_SUCCESS;
    if (!modes) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "modes is null");
    modes[0] = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateViewConfigurations(XrInstance instance, XrSystemId system, uint32_t capacity,
                                                      uint32_t* count, XrViewConfigurationType* types) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != kSystemId) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = 1;
    if (capacity == 0) return XR_SUCCESS;
    if (!types) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "types is null");
    types[0] = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetViewConfigurationProperties(XrInstance instance, XrSystemId system,
                                                         XrViewConfigurationType vc, XrViewConfigurationProperties* p) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != kSystemId) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (vc != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
        return reject(__func__, XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "only PRIMARY_STEREO");
    if (!p || p->type != XR_TYPE_VIEW_CONFIGURATION_PROPERTIES)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    p->viewConfigurationType = vc;
    p->fovMutable = XR_FALSE;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateViewConfigurationViews(XrInstance instance, XrSystemId system,
                                                          XrViewConfigurationType vc, uint32_t capacity, uint32_t* count,
                                                          XrViewConfigurationView* views) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != kSystemId) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (vc != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
        return reject(__func__, XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED, "only PRIMARY_STEREO");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = 2;
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < 2) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity < 2");
    for (int i = 0; i < 2; ++i) {
        if (views[i].type != XR_TYPE_VIEW_CONFIGURATION_VIEW)
            return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "views[i].type");
        views[i].recommendedImageRectWidth = 320;
        views[i].recommendedImageRectHeight = 240;
        views[i].maxImageRectWidth = 2048;
        views[i].maxImageRectHeight = 2048;
        views[i].recommendedSwapchainSampleCount = 1;
        views[i].maxSwapchainSampleCount = 1;
    }
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- paths
XrResult XRAPI_CALL mock_xrStringToPath(XrInstance instance, const char* str, XrPath* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!str || !out) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null argument");
    if (!valid_path_string(str)) return reject(__func__, XR_ERROR_PATH_FORMAT_INVALID, std::string("'") + str + "'");
    *out = intern_path(*inst, str);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrPathToString(XrInstance instance, XrPath path, uint32_t capacity, uint32_t* count, char* buffer) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    const std::string* s = path_string(*inst, path);
    if (!s) return reject(__func__, XR_ERROR_PATH_INVALID, "path " + std::to_string(path));
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = static_cast<uint32_t>(s->size() + 1);
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < *count) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    std::memcpy(buffer, s->c_str(), s->size() + 1);
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- dispatch
// Lost instances and sessions (faults instance_lost, session_loss) answer every call with the
// loss, decided here for all entry points at once from the call's first argument: the handle
// whose instance or session is lost. Swapchains and calls without a handle are not checked.
namespace {

XrResult loss_of(const Instance* inst) {
    return inst && fault_active(*inst, FaultKind::kInstanceLost) ? XR_ERROR_INSTANCE_LOST : XR_SUCCESS;
}
XrResult loss_of(const Session* s) {
    if (!s) return XR_SUCCESS;
    const XrResult r = loss_of(s->instance);
    return XR_FAILED(r) ? r : s->lost ? XR_ERROR_SESSION_LOST : XR_SUCCESS;
}
XrResult loss_of(XrInstance h) { return loss_of(get<Instance>(h, Tag::Instance)); }
XrResult loss_of(XrSession h) { return loss_of(get<Session>(h, Tag::Session)); }
XrResult loss_of(XrSpace h) {
    const Space* sp = get<Space>(h, Tag::Space);
    return sp ? loss_of(sp->session) : XR_SUCCESS;
}
XrResult loss_of(XrActionSet h) {
    const ActionSet* set = get<ActionSet>(h, Tag::ActionSet);
    return set ? loss_of(set->instance) : XR_SUCCESS;
}
XrResult loss_of(XrAction h) {
    const Action* a = get<Action>(h, Tag::Action);
    return a ? loss_of(a->set->instance) : XR_SUCCESS;
}
template <typename T>
XrResult loss_of(T) {
    return XR_SUCCESS;
}

// mock_xrFoo behind the loss check (the lock only for the check: xrWaitFrame sleeps unlocked).
template <auto F, typename Fn = decltype(F)>
struct LossChecked;
template <auto F, typename H, typename... A>
struct LossChecked<F, XrResult (*)(H, A...)> {
    static XrResult XRAPI_CALL call(H h, A... a) {
        {
            std::lock_guard<std::recursive_mutex> lock(big_lock());
            const XrResult lost = loss_of(h);
            if (XR_FAILED(lost)) return lost;
        }
        return F(h, a...);
    }
};

}  // namespace

struct Entry {
    const char* name;
    PFN_xrVoidFunction fn;
    PFN_xrVoidFunction loss_checked;
    const char* extension;
};
#define MOCK_ENTRY(name)                                                                                             \
    {#name, reinterpret_cast<PFN_xrVoidFunction>(&mock_##name),                                                      \
     reinterpret_cast<PFN_xrVoidFunction>(&LossChecked<&mock_##name>::call), nullptr},
#define MOCK_EXT_ENTRY(name, ext)                                                                                    \
    {#name, reinterpret_cast<PFN_xrVoidFunction>(&mock_##name),                                                      \
     reinterpret_cast<PFN_xrVoidFunction>(&LossChecked<&mock_##name>::call), ext},

XrResult XRAPI_CALL mock_xrGetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* function);

static const Entry kEntries[] = {MOCK_CORE_FUNCTIONS(MOCK_ENTRY) MOCK_EXTENSION_FUNCTIONS(MOCK_EXT_ENTRY)};

XrResult XRAPI_CALL mock_xrGetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* function) {
    if (!name || !function) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null argument");
    *function = nullptr;
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (instance != XR_NULL_HANDLE && !inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    for (const Entry& e : kEntries) {
        if (std::strcmp(e.name, name) != 0) continue;
        if (!inst) {  // only the global functions without an instance
            const bool global = !std::strcmp(name, "xrEnumerateInstanceExtensionProperties") ||
                                !std::strcmp(name, "xrEnumerateApiLayerProperties") || !std::strcmp(name, "xrCreateInstance") ||
                                !std::strcmp(name, "xrGetInstanceProcAddr");
            if (!global) return reject(__func__, XR_ERROR_HANDLE_INVALID, std::string(name) + " needs an instance");
        } else if (e.extension && !inst->has(e.extension)) {
            return XR_ERROR_FUNCTION_UNSUPPORTED;
        }
        // Destroying what was lost is how an app recovers: those calls answer as always.
        const bool unchecked = !std::strncmp(name, "xrDestroy", 9) || !std::strcmp(name, "xrGetInstanceProcAddr");
        *function = unchecked ? e.fn : e.loss_checked;
        return XR_SUCCESS;
    }
    return XR_ERROR_FUNCTION_UNSUPPORTED;
}

XrResult XRAPI_CALL mock_xrEnumerateApiLayerProperties(uint32_t capacity, uint32_t* count, XrApiLayerProperties*) {
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = 0;
    return XR_SUCCESS;
}

}  // namespace mock

extern "C" MOCK_EXPORT XrResult XRAPI_CALL
xrNegotiateLoaderRuntimeInterface(const XrNegotiateLoaderInfo* info, XrNegotiateRuntimeRequest* request) {
    using namespace mock;
    if (!info || info->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
        info->structVersion != XR_LOADER_INFO_STRUCT_VERSION || info->structSize != sizeof(XrNegotiateLoaderInfo))
        return reject(__func__, XR_ERROR_INITIALIZATION_FAILED, "malformed XrNegotiateLoaderInfo");
    if (!request || request->structType != XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST ||
        request->structVersion != XR_RUNTIME_INFO_STRUCT_VERSION || request->structSize != sizeof(XrNegotiateRuntimeRequest))
        return reject(__func__, XR_ERROR_INITIALIZATION_FAILED, "malformed XrNegotiateRuntimeRequest");
    if (info->minInterfaceVersion > XR_CURRENT_LOADER_RUNTIME_VERSION ||
        info->maxInterfaceVersion < XR_CURRENT_LOADER_RUNTIME_VERSION)
        return reject(__func__, XR_ERROR_INITIALIZATION_FAILED, "interface version");
    {
        std::lock_guard<std::recursive_mutex> lock(big_lock());
        g_boot_errors.clear();
        g_boot_config = load_config(&g_boot_errors);
    }
    request->runtimeInterfaceVersion = XR_CURRENT_LOADER_RUNTIME_VERSION;
    request->runtimeApiVersion = XR_CURRENT_API_VERSION;
    request->getInstanceProcAddr = mock_xrGetInstanceProcAddr;
    return XR_SUCCESS;
}
