// Windows only (loader_role.h): the OpenXR entry points of the test client, answered by the loader's
// role played here or by a Khronos openxr_loader.dll.
#include "loader_role.h"

#include <windows.h>

#include <openxr/openxr.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "xr/loader_interfaces.h"

namespace loader_role {
namespace {

using nlohmann::json;

std::wstring wide(const std::string& s) {
    if (s.empty()) return {};
    const int n = MultiByteToWideChar(CP_UTF8, 0, s.data(), int(s.size()), nullptr, 0);
    std::wstring w(size_t(n), L'\0');
    MultiByteToWideChar(CP_UTF8, 0, s.data(), int(s.size()), w.data(), n);
    return w;
}

std::string narrow(const std::wstring& w) {
    if (w.empty()) return {};
    const int n = WideCharToMultiByte(CP_UTF8, 0, w.data(), int(w.size()), nullptr, 0, nullptr, nullptr);
    std::string s(size_t(n), '\0');
    WideCharToMultiByte(CP_UTF8, 0, w.data(), int(w.size()), s.data(), n, nullptr, nullptr);
    return s;
}

bool env_set(const std::string& name) {  // as the loader's PlatformUtilsGetEnvSet: the variable exists
    return !name.empty() && GetEnvironmentVariableW(wide(name).c_str(), nullptr, 0) > 0;
}

std::string last_error_text() {
    const DWORD err = GetLastError();
    wchar_t* text = nullptr;
    FormatMessageW(FORMAT_MESSAGE_ALLOCATE_BUFFER | FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr, err,
                   0, reinterpret_cast<LPWSTR>(&text), 0, nullptr);
    std::string out = "error " + std::to_string(err);
    if (text) {
        std::string t = narrow(text);
        while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
        out += ": " + t;
        LocalFree(text);
    }
    return out;
}

struct Layer {
    std::string name, manifest, library;
    std::vector<XrExtensionProperties> extensions;
    HMODULE module = nullptr;
    PFN_xrGetInstanceProcAddr gipa = nullptr;
    PFN_xrCreateApiLayerInstance create = nullptr;
};

struct State {
    std::mutex mutex;
    std::string khronos;       // the Khronos loader's path, or "" for the role
    HMODULE khronos_module = nullptr;
    bool loaded = false;       // the role: registry and manifests read
    XrResult load_result = XR_SUCCESS;
    std::vector<std::string> report;
    std::vector<Layer> layers;  // the chain, outermost first
    HMODULE runtime_module = nullptr;
    PFN_xrGetInstanceProcAddr runtime_gipa = nullptr;
    PFN_xrGetInstanceProcAddr top_gipa = nullptr;  // after xrCreateInstance: the chain's first
};

State& state() {
    static State s;
    return s;
}

json read_manifest(const std::string& path, std::string* error) {
    std::ifstream f(std::filesystem::path(wide(path)), std::ios::binary);
    if (!f) {
        *error = path + ": cannot open";
        return {};
    }
    std::stringstream ss;
    ss << f.rdbuf();
    try {
        return json::parse(ss.str());
    } catch (const std::exception& e) {
        *error = path + ": not JSON (" + e.what() + ")";
        return {};
    }
}

// As the Khronos loader: a library_path with a separator is absolute or relative to the
// manifest's folder; a bare file name is left to LoadLibrary's search.
std::string library_of(const std::string& manifest, const std::string& library_path) {
    if (library_path.find_first_of("/\\") == std::string::npos) return library_path;
    const std::filesystem::path lib(wide(library_path));
    if (lib.is_absolute()) return library_path;
    return narrow((std::filesystem::path(wide(manifest)).parent_path() / lib).lexically_normal().wstring());
}

std::string registry_string(HKEY hive, const wchar_t* key, const wchar_t* value) {
    wchar_t buf[2048]{};
    DWORD size = sizeof buf;
    // REG_SZ as the Khronos loader reads it (its RRF_RT_REG_SZ | REG_EXPAND_SZ is RRF_RT_REG_SZ).
    if (RegGetValueW(hive, key, value, RRF_RT_REG_SZ, nullptr, buf, &size) != ERROR_SUCCESS) return {};
    return narrow(buf);
}

std::vector<std::string> implicit_layer_manifests(std::vector<std::string>* report) {
    std::vector<std::string> out;
    for (HKEY hive : {HKEY_LOCAL_MACHINE, HKEY_CURRENT_USER}) {
        const char* hive_name = hive == HKEY_LOCAL_MACHINE ? "HKLM" : "HKCU";
        HKEY key;
        if (RegOpenKeyExW(hive, L"SOFTWARE\\Khronos\\OpenXR\\1\\ApiLayers\\Implicit", 0, KEY_QUERY_VALUE, &key) != ERROR_SUCCESS)
            continue;
        for (DWORD i = 0;; ++i) {
            wchar_t name[1024];
            DWORD name_size = 1023, type = 0, value = 1, value_size = sizeof value;
            const LONG r = RegEnumValueW(key, i, name, &name_size, nullptr, &type, reinterpret_cast<LPBYTE>(&value), &value_size);
            if (r == ERROR_NO_MORE_ITEMS) break;
            if (r != ERROR_SUCCESS && r != ERROR_MORE_DATA) break;
            const std::string path = narrow(std::wstring(name, name_size));
            if (r == ERROR_SUCCESS && type == REG_DWORD && value_size == sizeof value && value == 0) {
                out.push_back(path);
                report->push_back(std::string("implicit layer manifest (") + hive_name + "): " + path);
            } else {
                report->push_back(std::string("implicit layer manifest (") + hive_name + ") " + path +
                                  " skipped: its value is not the DWORD 0");
            }
        }
        RegCloseKey(key);
    }
    return out;
}

XrResult load_runtime(State& s) {
    const std::string manifest = registry_string(HKEY_LOCAL_MACHINE, L"SOFTWARE\\Khronos\\OpenXR\\1", L"ActiveRuntime");
    if (manifest.empty()) {
        s.report.push_back("no runtime: HKLM\\SOFTWARE\\Khronos\\OpenXR\\1 has no ActiveRuntime value");
        return XR_ERROR_RUNTIME_UNAVAILABLE;
    }
    std::string error;
    const json m = read_manifest(manifest, &error);
    if (!error.empty() || !m.contains("runtime") || !m["runtime"].contains("library_path") ||
        !m["runtime"]["library_path"].is_string()) {
        s.report.push_back("runtime manifest " + manifest + ": " + (error.empty() ? "no runtime.library_path" : error));
        return XR_ERROR_RUNTIME_UNAVAILABLE;
    }
    const std::string library = library_of(manifest, m["runtime"]["library_path"].get<std::string>());
    s.runtime_module = LoadLibraryW(wide(library).c_str());
    if (!s.runtime_module) {
        s.report.push_back("runtime " + library + ": LoadLibraryW failed (" + last_error_text() + ")");
        return XR_ERROR_RUNTIME_UNAVAILABLE;
    }
    auto negotiate = reinterpret_cast<PFN_xrNegotiateLoaderRuntimeInterface>(
        reinterpret_cast<void*>(GetProcAddress(s.runtime_module, "xrNegotiateLoaderRuntimeInterface")));
    if (!negotiate) {
        s.report.push_back("runtime " + library + ": no xrNegotiateLoaderRuntimeInterface export");
        return XR_ERROR_RUNTIME_UNAVAILABLE;
    }
    XrNegotiateLoaderInfo li{XR_LOADER_INTERFACE_STRUCT_LOADER_INFO, XR_LOADER_INFO_STRUCT_VERSION, sizeof(XrNegotiateLoaderInfo),
                             1, XR_CURRENT_LOADER_RUNTIME_VERSION, XR_MAKE_VERSION(1, 0, 0), XR_CURRENT_API_VERSION};
    XrNegotiateRuntimeRequest rr{XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST, XR_RUNTIME_INFO_STRUCT_VERSION,
                                 sizeof(XrNegotiateRuntimeRequest)};
    const XrResult r = negotiate(&li, &rr);
    if (XR_FAILED(r) || !rr.getInstanceProcAddr) {
        s.report.push_back("runtime " + library + ": negotiation failed (XrResult " + std::to_string(int(r)) + ")");
        return XR_ERROR_RUNTIME_UNAVAILABLE;
    }
    s.runtime_gipa = rr.getInstanceProcAddr;
    s.report.push_back("runtime: " + library + " (from " + manifest + ")");
    return XR_SUCCESS;
}

void load_layer(State& s, const std::string& manifest) {
    std::string error;
    const json m = read_manifest(manifest, &error);
    if (!error.empty()) {
        s.report.push_back("layer manifest " + error + ": skipped");
        return;
    }
    const json& l = m.contains("api_layer") ? m["api_layer"] : json();
    if (!l.is_object() || !l.contains("name") || !l.contains("library_path") || !l["name"].is_string() ||
        !l["library_path"].is_string()) {
        s.report.push_back("layer manifest " + manifest + ": no api_layer.name or library_path: skipped");
        return;
    }
    Layer layer;
    layer.name = l["name"].get<std::string>();
    layer.manifest = manifest;
    // Implicit layers must name a disable_environment; set (to anything), it turns the layer off.
    if (!l.contains("disable_environment") || !l["disable_environment"].is_string()) {
        s.report.push_back("layer " + layer.name + ": implicit layer without disable_environment: skipped");
        return;
    }
    const std::string disable = l["disable_environment"].get<std::string>();
    if (env_set(disable)) {
        s.report.push_back("layer " + layer.name + ": disabled by " + disable);
        return;
    }
    if (l.contains("enable_environment") && l["enable_environment"].is_string() &&
        !env_set(l["enable_environment"].get<std::string>())) {
        s.report.push_back("layer " + layer.name + ": not enabled (" + l["enable_environment"].get<std::string>() + " unset)");
        return;
    }
    layer.library = library_of(manifest, l["library_path"].get<std::string>());
    if (l.contains("instance_extensions") && l["instance_extensions"].is_array())
        for (const json& e : l["instance_extensions"]) {
            if (!e.contains("name") || !e["name"].is_string()) continue;
            XrExtensionProperties p{XR_TYPE_EXTENSION_PROPERTIES};
            std::strncpy(p.extensionName, e["name"].get<std::string>().c_str(), XR_MAX_EXTENSION_NAME_SIZE - 1);
            p.extensionVersion = e.contains("extension_version") && e["extension_version"].is_number()
                                     ? e["extension_version"].get<uint32_t>()
                                     : std::atoi(e.value("extension_version", std::string("1")).c_str());
            layer.extensions.push_back(p);
        }
    layer.module = LoadLibraryW(wide(layer.library).c_str());
    if (!layer.module) {
        s.report.push_back("layer " + layer.name + ": LoadLibraryW(" + layer.library + ") failed (" + last_error_text() + ")");
        return;
    }
    std::string negotiate_name = "xrNegotiateLoaderApiLayerInterface";
    if (l.contains("functions") && l["functions"].is_object() && l["functions"].contains(negotiate_name))
        negotiate_name = l["functions"][negotiate_name].get<std::string>();
    auto negotiate = reinterpret_cast<PFN_xrNegotiateLoaderApiLayerInterface>(
        reinterpret_cast<void*>(GetProcAddress(layer.module, negotiate_name.c_str())));
    if (!negotiate) {
        s.report.push_back("layer " + layer.name + ": no " + negotiate_name + " export: skipped");
        FreeLibrary(layer.module);
        return;
    }
    XrNegotiateLoaderInfo li{XR_LOADER_INTERFACE_STRUCT_LOADER_INFO, XR_LOADER_INFO_STRUCT_VERSION, sizeof(XrNegotiateLoaderInfo),
                             1, XR_CURRENT_LOADER_API_LAYER_VERSION, XR_MAKE_VERSION(1, 0, 0), XR_CURRENT_API_VERSION};
    XrNegotiateApiLayerRequest lr{XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST, XR_API_LAYER_INFO_STRUCT_VERSION,
                                  sizeof(XrNegotiateApiLayerRequest)};
    const XrResult r = negotiate(&li, layer.name.c_str(), &lr);
    if (XR_FAILED(r) || !lr.getInstanceProcAddr || !lr.createApiLayerInstance) {
        s.report.push_back("layer " + layer.name + ": negotiation failed (XrResult " + std::to_string(int(r)) + "): skipped");
        FreeLibrary(layer.module);
        return;
    }
    layer.gipa = lr.getInstanceProcAddr;
    layer.create = lr.createApiLayerInstance;
    s.report.push_back("layer " + layer.name + ": " + layer.library + " (negotiated, interface " +
                       std::to_string(lr.layerInterfaceVersion) + ")");
    s.layers.push_back(std::move(layer));
}

// The role's first call: the registry and every manifest, once.
XrResult load(State& s) {
    if (s.loaded) return s.load_result;
    s.loaded = true;
    s.load_result = load_runtime(s);
    if (XR_FAILED(s.load_result)) return s.load_result;
    for (const std::string& m : implicit_layer_manifests(&s.report)) load_layer(s, m);
    if (s.layers.empty()) s.report.push_back("no layer in the chain: the app talks to the runtime directly");
    return s.load_result;
}

template <typename PFN>
PFN khronos_export(const char* name) {
    return reinterpret_cast<PFN>(reinterpret_cast<void*>(GetProcAddress(state().khronos_module, name)));
}

XRAPI_ATTR XrResult XRAPI_CALL terminator_create(const XrInstanceCreateInfo* info, const XrApiLayerCreateInfo*,
                                                 XrInstance* instance) {
    PFN_xrCreateInstance create = nullptr;
    const XrResult r = state().runtime_gipa(XR_NULL_HANDLE, "xrCreateInstance", reinterpret_cast<PFN_xrVoidFunction*>(&create));
    if (XR_FAILED(r) || !create) return XR_ERROR_RUNTIME_FAILURE;
    return create(info, instance);
}

// The instance's functions, looked up through the top of the chain once it exists.
struct Dispatch {
#define ROLE_FUNCTIONS(_)                                                                                                  \
    _(xrGetInstanceProperties) _(xrGetSystem) _(xrCreateSession) _(xrPollEvent) _(xrBeginSession) _(xrEndSession)       \
    _(xrWaitFrame) _(xrBeginFrame) _(xrEndFrame) _(xrRequestExitSession) _(xrDestroySession) _(xrDestroyInstance)          \
    _(xrCreateReferenceSpace) _(xrDestroySpace)
#define ROLE_MEMBER(name) PFN_##name name = nullptr;
    ROLE_FUNCTIONS(ROLE_MEMBER)
#undef ROLE_MEMBER
} g_dispatch;

void fill_dispatch(XrInstance instance) {
    const PFN_xrGetInstanceProcAddr gipa = state().top_gipa;
#define ROLE_GET(name) gipa(instance, #name, reinterpret_cast<PFN_xrVoidFunction*>(&g_dispatch.name));
    ROLE_FUNCTIONS(ROLE_GET)
#undef ROLE_GET
}

}  // namespace

bool init(const Setup& setup, std::string* error) {
    State& s = state();
    s.khronos = setup.khronos_loader;
    if (s.khronos.empty()) return true;
    s.khronos_module = LoadLibraryW(wide(s.khronos).c_str());
    if (!s.khronos_module) {
        *error = "cannot load the Khronos loader " + s.khronos + " (" + last_error_text() + ")";
        return false;
    }
    if (!khronos_export<PFN_xrGetInstanceProcAddr>("xrGetInstanceProcAddr") ||
        !khronos_export<PFN_xrCreateInstance>("xrCreateInstance")) {
        *error = s.khronos + " does not export xrGetInstanceProcAddr and xrCreateInstance: not an OpenXR loader";
        return false;
    }
    return true;
}

const std::vector<std::string>& report() { return state().report; }

}  // namespace loader_role

using namespace loader_role;

extern "C" {

XRAPI_ATTR XrResult XRAPI_CALL xrEnumerateInstanceExtensionProperties(const char* layerName, uint32_t capacity, uint32_t* count,
                                                                       XrExtensionProperties* properties) {
    State& s = state();
    if (s.khronos_module)
        return khronos_export<PFN_xrEnumerateInstanceExtensionProperties>("xrEnumerateInstanceExtensionProperties")(
            layerName, capacity, count, properties);
    std::lock_guard<std::mutex> lock(s.mutex);
    if (const XrResult r = load(s); XR_FAILED(r)) return r;
    if (!count) return XR_ERROR_VALIDATION_FAILURE;
    // The runtime's extensions, then the enabled layers' (their manifests list them), once each.
    PFN_xrEnumerateInstanceExtensionProperties rt = nullptr;
    s.runtime_gipa(XR_NULL_HANDLE, "xrEnumerateInstanceExtensionProperties", reinterpret_cast<PFN_xrVoidFunction*>(&rt));
    if (!rt) return XR_ERROR_RUNTIME_FAILURE;
    uint32_t n = 0;
    if (const XrResult r = rt(nullptr, 0, &n, nullptr); XR_FAILED(r)) return r;
    std::vector<XrExtensionProperties> all(n, XrExtensionProperties{XR_TYPE_EXTENSION_PROPERTIES});
    if (const XrResult r = rt(nullptr, n, &n, all.data()); XR_FAILED(r)) return r;
    all.resize(n);
    std::set<std::string> names;
    for (const auto& e : all) names.insert(e.extensionName);
    for (const Layer& l : s.layers)
        for (const auto& e : l.extensions)
            if (names.insert(e.extensionName).second) all.push_back(e);
    *count = uint32_t(all.size());
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < all.size()) return XR_ERROR_SIZE_INSUFFICIENT;
    for (size_t i = 0; i < all.size(); ++i) properties[i] = all[i];
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL xrCreateInstance(const XrInstanceCreateInfo* info, XrInstance* instance) {
    State& s = state();
    if (s.khronos_module) {
        const XrResult r = khronos_export<PFN_xrCreateInstance>("xrCreateInstance")(info, instance);
        if (XR_SUCCEEDED(r)) {
            s.top_gipa = khronos_export<PFN_xrGetInstanceProcAddr>("xrGetInstanceProcAddr");
            fill_dispatch(*instance);
        }
        return r;
    }
    std::lock_guard<std::mutex> lock(s.mutex);
    if (const XrResult r = load(s); XR_FAILED(r)) return r;
    XrResult r;
    if (s.layers.empty()) {
        r = terminator_create(info, nullptr, instance);
        s.top_gipa = s.runtime_gipa;
    } else {
        // nexts[i] tells layer i who comes after it: layer i + 1, or the runtime.
        std::vector<XrApiLayerNextInfo> nexts(s.layers.size());
        for (size_t i = 0; i < s.layers.size(); ++i) {
            XrApiLayerNextInfo& n = nexts[i];
            n.structType = XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO;
            n.structVersion = XR_API_LAYER_NEXT_INFO_STRUCT_VERSION;
            n.structSize = sizeof(XrApiLayerNextInfo);
            std::strncpy(n.layerName, s.layers[i].name.c_str(), XR_MAX_API_LAYER_NAME_SIZE - 1);
            const bool last = i + 1 == s.layers.size();
            n.nextGetInstanceProcAddr = last ? s.runtime_gipa : s.layers[i + 1].gipa;
            n.nextCreateApiLayerInstance = last ? terminator_create : s.layers[i + 1].create;
            n.next = last ? nullptr : &nexts[i + 1];
        }
        XrApiLayerCreateInfo ci{};
        ci.structType = XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO;
        ci.structVersion = XR_API_LAYER_CREATE_INFO_STRUCT_VERSION;
        ci.structSize = sizeof(XrApiLayerCreateInfo);
        ci.loaderInstance = &s;
        ci.nextInfo = nexts.data();
        r = s.layers.front().create(info, &ci, instance);
        s.top_gipa = s.layers.front().gipa;
    }
    if (XR_SUCCEEDED(r)) fill_dispatch(*instance);
    return r;
}

XRAPI_ATTR XrResult XRAPI_CALL xrGetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* function) {
    State& s = state();
    if (s.khronos_module) return khronos_export<PFN_xrGetInstanceProcAddr>("xrGetInstanceProcAddr")(instance, name, function);
    if (!s.top_gipa) return XR_ERROR_HANDLE_INVALID;
    return s.top_gipa(instance, name, function);
}

#define ROLE_FORWARD(name, params, args)                                 \
    XRAPI_ATTR XrResult XRAPI_CALL name params {                         \
        if (!g_dispatch.name) return XR_ERROR_HANDLE_INVALID;            \
        return g_dispatch.name args;                                     \
    }
ROLE_FORWARD(xrGetInstanceProperties, (XrInstance i, XrInstanceProperties* p), (i, p))
ROLE_FORWARD(xrGetSystem, (XrInstance i, const XrSystemGetInfo* g, XrSystemId* id), (i, g, id))
ROLE_FORWARD(xrCreateSession, (XrInstance i, const XrSessionCreateInfo* c, XrSession* s), (i, c, s))
ROLE_FORWARD(xrPollEvent, (XrInstance i, XrEventDataBuffer* e), (i, e))
ROLE_FORWARD(xrBeginSession, (XrSession s, const XrSessionBeginInfo* b), (s, b))
ROLE_FORWARD(xrEndSession, (XrSession s), (s))
ROLE_FORWARD(xrWaitFrame, (XrSession s, const XrFrameWaitInfo* w, XrFrameState* f), (s, w, f))
ROLE_FORWARD(xrBeginFrame, (XrSession s, const XrFrameBeginInfo* b), (s, b))
ROLE_FORWARD(xrEndFrame, (XrSession s, const XrFrameEndInfo* e), (s, e))
ROLE_FORWARD(xrRequestExitSession, (XrSession s), (s))
ROLE_FORWARD(xrDestroySession, (XrSession s), (s))
ROLE_FORWARD(xrCreateReferenceSpace, (XrSession s, const XrReferenceSpaceCreateInfo* c, XrSpace* sp), (s, c, sp))
ROLE_FORWARD(xrDestroySpace, (XrSpace sp), (sp))
#undef ROLE_FORWARD

XRAPI_ATTR XrResult XRAPI_CALL xrDestroyInstance(XrInstance instance) {
    if (!g_dispatch.xrDestroyInstance) return XR_ERROR_HANDLE_INVALID;
    const XrResult r = g_dispatch.xrDestroyInstance(instance);
    g_dispatch = Dispatch{};
    state().top_gipa = nullptr;
    return r;
}

}  // extern "C"
