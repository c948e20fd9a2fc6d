// Negotiation with the loader, instance creation/destruction and xrGetInstanceProcAddr.
#include "layer/instance.h"

#include <cstdio>
#include <cstring>
#include <string>

#include "layer/api.h"
#include "layer/entry_point.h"
#include "xr/loader_interfaces.h"
#include "layer/platform.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {

HandleMap<XrInstance, InstanceState, 8> g_instances;
// The most recent instance's next-layer lookup, for the few global functions called without an
// instance (xrEnumerateInstanceExtensionProperties for another layer).
std::atomic<PFN_xrGetInstanceProcAddr> g_last_next_gipa{nullptr};

// Extension names the next layer / runtime offers (without any layer's).
std::vector<std::string> runtime_extensions(PFN_xrGetInstanceProcAddr next_gipa) {
    std::vector<std::string> names;
    PFN_xrEnumerateInstanceExtensionProperties enumerate = nullptr;
    if (XR_FAILED(next_gipa(XR_NULL_HANDLE, "xrEnumerateInstanceExtensionProperties",
                            reinterpret_cast<PFN_xrVoidFunction*>(&enumerate))) || !enumerate)
        return names;
    uint32_t n = 0;
    if (XR_FAILED(enumerate(nullptr, 0, &n, nullptr)) || n == 0) return names;
    std::vector<XrExtensionProperties> props(n, XrExtensionProperties{XR_TYPE_EXTENSION_PROPERTIES});
    if (XR_FAILED(enumerate(nullptr, n, &n, props.data()))) return names;
    for (uint32_t i = 0; i < n && i < props.size(); ++i) names.emplace_back(props[i].extensionName);
    return names;
}

// The app's extension list minus those the layer implements itself (the runtime does not know
// them; the loader accepted them from our manifest). Names stay owned by the app's create info.
// An extension the runtime has natively is passed through unless override_runtime_body_tracking;
// serving an extension that is served with another's functions (LayerExtension::served_with)
// means serving that one too.
std::vector<const char*> filter_enabled_extensions(const XrInstanceCreateInfo& info, const Config& cfg,
                                                   const std::vector<std::string>& native,
                                                   std::vector<std::string>* out_layer_served) {
    auto listed = [](const std::vector<std::string>& v, const char* name) {
        for (const auto& x : v)
            if (x == name) return true;
        return false;
    };
    auto ours = [&](const char* name) {
        if (!find_layer_extension(name) || !listed(cfg.extensions, name)) return false;
        if (listed(native, name) && !cfg.override_runtime_body_tracking) {
            IB_INFO("%s: the runtime provides it, passed through (config override_runtime_body_tracking=false)", name);
            return false;
        }
        return true;
    };
    std::vector<bool> served(info.enabledExtensionCount, false);
    for (uint32_t i = 0; i < info.enabledExtensionCount; ++i) served[i] = ours(info.enabledExtensionNames[i]);
    std::vector<const char*> also_served;
    for (uint32_t i = 0; i < info.enabledExtensionCount; ++i) {
        const LayerExtension* e = find_layer_extension(info.enabledExtensionNames[i]);
        if (served[i] && e->served_with) also_served.push_back(e->served_with);
    }
    std::vector<const char*> down;
    for (uint32_t i = 0; i < info.enabledExtensionCount; ++i) {
        const char* name = info.enabledExtensionNames[i];
        for (const char* with : also_served) served[i] = served[i] || std::strcmp(name, with) == 0;
        if (served[i]) out_layer_served->push_back(name);
        else down.push_back(name);
    }
    return down;
}

bool check_create_info(const XrApiLayerCreateInfo* li) {
    if (!li || li->structType != XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO ||
        li->structVersion != XR_API_LAYER_CREATE_INFO_STRUCT_VERSION || li->structSize != sizeof(XrApiLayerCreateInfo))
        return false;
    const XrApiLayerNextInfo* n = li->nextInfo;
    return n && n->structType == XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO &&
           n->structVersion == XR_API_LAYER_NEXT_INFO_STRUCT_VERSION && n->structSize == sizeof(XrApiLayerNextInfo) &&
           std::strcmp(n->layerName, kLayerName) == 0 && n->nextGetInstanceProcAddr && n->nextCreateApiLayerInstance;
}

void apply_logging(const Config& cfg, const std::vector<std::string>& messages) {
    log_set_level(cfg.log_level);
    if (!cfg.log_file.empty()) log_set_file(cfg.log_file);
    for (const auto& m : messages) IB_WARN("config: %s", m.c_str());
    std::string keys;  // every key with its value, as intentbody doctor shows them
    for (const auto& [key, value] : describe_config(cfg)) keys += " " + key + "=" + value;
    IB_INFO("config %s:%s", cfg.source.empty() ? "(built-in defaults)" : cfg.source.c_str(), keys.c_str());
}

XrResult XRAPI_CALL layer_xrCreateApiLayerInstance(const XrInstanceCreateInfo* info, const XrApiLayerCreateInfo* li,
                                                   XrInstance* out_instance) {
    return guarded("xrCreateApiLayerInstance", [&]() -> XrResult {
        if (!check_create_info(li))
            return IB_FAIL(XR_ERROR_INITIALIZATION_FAILED, "the loader's XrApiLayerCreateInfo/XrApiLayerNextInfo is malformed or not for this layer");
        if (!info || !out_instance) return XR_ERROR_VALIDATION_FAILURE;
        std::vector<std::string> messages;
        auto state = std::make_unique<InstanceState>();
        try {
            state->config = load_layer_config(platform::this_library_path(), &messages);
        } catch (const std::exception& e) {  // a bad config never fails the app's xrCreateInstance
            state->config = Config{};
            messages.push_back(std::string("cannot read the config (") + e.what() + "); using all defaults");
        }
        apply_logging(state->config, messages);

        std::vector<std::string> served;
        // Ask the end of the chain (the loader's terminator, in front of the runtime) rather than the
        // next layer: a layer below us may not accept global calls without an instance.
        const XrApiLayerNextInfo* last = li->nextInfo;
        while (last->next) last = last->next;
        std::vector<const char*> down = filter_enabled_extensions(
            *info, state->config, runtime_extensions(last->nextGetInstanceProcAddr), &served);
        XrInstanceCreateInfo down_info = *info;
        down_info.enabledExtensionCount = static_cast<uint32_t>(down.size());
        down_info.enabledExtensionNames = down.empty() ? nullptr : down.data();
        XrApiLayerCreateInfo down_li = *li;
        down_li.nextInfo = li->nextInfo->next;
        const XrResult res = li->nextInfo->nextCreateApiLayerInstance(&down_info, &down_li, out_instance);
        if (XR_FAILED(res)) return res;

        state->handle = *out_instance;
        state->next_gipa = li->nextInfo->nextGetInstanceProcAddr;
        state->app_name = info->applicationInfo.applicationName;
        state->api_version = info->applicationInfo.apiVersion;
        for (uint32_t i = 0; i < info->enabledExtensionCount; ++i)
            state->enabled_extensions.emplace_back(info->enabledExtensionNames[i]);
        state->layer_extensions = served;
        const int missing = fill_dispatch_table(*out_instance, state->next_gipa, &state->next);
        if (missing) IB_DEBUG("next layer lacks %d core functions", missing);
        g_last_next_gipa.store(state->next_gipa);
        if (!g_instances.insert(*out_instance, state.get())) {
            // Without its state the layer could not dispatch this instance's calls (each would be
            // XR_ERROR_HANDLE_INVALID): undo it and say so instead.
            IB_ERROR("too many live instances in this process; xrCreateInstance fails with XR_ERROR_LIMIT_REACHED");
            if (state->next.xrDestroyInstance) state->next.xrDestroyInstance(*out_instance);
            *out_instance = XR_NULL_HANDLE;
            return XR_ERROR_LIMIT_REACHED;
        }
        IB_INFO("active in '%s' (%zu extensions enabled, %zu served by the layer)", state->app_name.c_str(),
                state->enabled_extensions.size(), served.size());
        state.release();
        return res;
    });
}

}  // namespace

XrResult XRAPI_CALL layer_xrDestroyInstance(XrInstance instance) {
    return guarded("xrDestroyInstance", [&]() -> XrResult {
        InstanceState* inst = g_instances.erase(instance);
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        // Sessions the app left alive die with the instance: flush their recordings first.
        inst->sessions.for_each([&](SessionState* s) { destroy_session_state(*inst, s->handle, false); });
        const XrResult res = inst->next.xrDestroyInstance(instance);
        delete inst;
        return res;
    });
}

XrResult XRAPI_CALL layer_xrEnumerateInstanceExtensionProperties(const char* layerName, uint32_t capacity,
                                                                 uint32_t* out_count, XrExtensionProperties* props) {
    return guarded("xrEnumerateInstanceExtensionProperties", [&]() -> XrResult {
        if (layerName && std::strcmp(layerName, kLayerName) == 0) {
            if (!out_count) return XR_ERROR_VALIDATION_FAILURE;
            const auto& exts = kLayerExtensions;
            *out_count = static_cast<uint32_t>(std::size(exts));
            if (capacity == 0) return XR_SUCCESS;
            if (!props) return XR_ERROR_VALIDATION_FAILURE;  // capacity > 0 needs an array
            if (capacity < std::size(exts)) return XR_ERROR_SIZE_INSUFFICIENT;
            for (size_t i = 0; i < std::size(exts); ++i) {
                if (props[i].type != XR_TYPE_EXTENSION_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
                std::snprintf(props[i].extensionName, XR_MAX_EXTENSION_NAME_SIZE, "%s", exts[i].name);
                props[i].extensionVersion = exts[i].spec_version;
            }
            return XR_SUCCESS;
        }
        PFN_xrGetInstanceProcAddr gipa = g_last_next_gipa.load();
        PFN_xrEnumerateInstanceExtensionProperties next = nullptr;
        if (!gipa || XR_FAILED(gipa(XR_NULL_HANDLE, "xrEnumerateInstanceExtensionProperties",
                                    reinterpret_cast<PFN_xrVoidFunction*>(&next))) || !next)
            return XR_ERROR_API_LAYER_NOT_PRESENT;
        return next(layerName, capacity, out_count, props);
    });
}

// Unlinks the structs the layer fills (strict runtimes reject unknown types), calls down, relinks
// and fills them.
XrResult XRAPI_CALL layer_xrGetSystemProperties(XrInstance instance, XrSystemId system, XrSystemProperties* props) {
    return guarded("xrGetSystemProperties", [&]() -> XrResult {
        InstanceState* inst = find_instance(instance);
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        if (!props) return inst->next.xrGetSystemProperties(instance, system, props);
        struct Taken {
            XrBaseOutStructure* node;
            XrBaseOutStructure* prev;
        };
        Taken taken[8];
        int n = 0;
        auto* prev = reinterpret_cast<XrBaseOutStructure*>(props);
        for (auto* node = prev->next; node && n < 8;) {
            bool fill = false;
            for (const LayerExtension& e : kLayerExtensions)
                fill = fill || (e.system_properties == node->type && inst->layer_serves(e.name));
            if (fill) {
                taken[n++] = {node, prev};
                prev->next = node->next;
            } else {
                prev = node;
            }
            node = prev->next;
        }
        const XrResult res = inst->next.xrGetSystemProperties(instance, system, props);
        for (int i = n - 1; i >= 0; --i) {  // relink in reverse: restores the app's order exactly
            taken[i].node->next = taken[i].prev->next;
            taken[i].prev->next = taken[i].node;
        }
        if (XR_SUCCEEDED(res))
            for (int i = 0; i < n; ++i) fill_system_properties(taken[i].node);
        return res;
    });
}

XrResult XRAPI_CALL layer_xrGetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* function) {
    return guarded("xrGetInstanceProcAddr", [&]() -> XrResult {
        if (!name || !function) return XR_ERROR_VALIDATION_FAILURE;
        InstanceState* inst = find_instance(instance);
        const char* extension = nullptr;
        if (PFN_xrVoidFunction ours = find_intercept(name, &extension)) {
            if (!extension || (inst && inst->layer_serves(extension))) {
                *function = ours;
                return XR_SUCCESS;
            }
            // Enabled but the runtime's own (passed through): its function, not ours.
            if (!inst || !inst->extension_enabled(extension)) {
                *function = nullptr;
                return XR_ERROR_FUNCTION_UNSUPPORTED;
            }
        }
        if (inst) return inst->next_gipa(instance, name, function);
        *function = nullptr;
        return instance == XR_NULL_HANDLE ? XR_ERROR_FUNCTION_UNSUPPORTED : XR_ERROR_HANDLE_INVALID;
    });
}

bool InstanceState::extension_enabled(const char* name) const {
    for (const auto& e : enabled_extensions)
        if (e == name) return true;
    return false;
}

bool InstanceState::layer_serves(const char* name) const {
    for (const auto& e : layer_extensions)
        if (e == name) return true;
    return false;
}

InstanceState* find_instance(XrInstance instance) { return g_instances.find(instance); }

InstanceState* first_instance() {
    InstanceState* found = nullptr;
    g_instances.for_each([&](InstanceState* inst) {
        if (!found) found = inst;
    });
    return found;
}

SessionState* only_session() {
    SessionState* found = nullptr;
    int n = 0;
    g_instances.for_each([&](InstanceState* inst) {
        inst->sessions.for_each([&](SessionState* s) {
            found = s;
            ++n;
        });
    });
    return n == 1 ? found : nullptr;
}

SessionState* find_session(XrSession session) {
    SessionState* found = nullptr;
    g_instances.for_each([&](InstanceState* inst) {
        if (!found) found = inst->sessions.find(session);
    });
    return found;
}

}  // namespace intentbody::layer

extern "C" {
INTENTBODY_EXPORT XrResult XRAPI_CALL xrNegotiateLoaderApiLayerInterface(const XrNegotiateLoaderInfo* loaderInfo, const char* layerName,
                                                       XrNegotiateApiLayerRequest* request) {
    using namespace intentbody::layer;
    return guarded("xrNegotiateLoaderApiLayerInterface", [&]() -> XrResult {
        if (!loaderInfo || loaderInfo->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
            loaderInfo->structVersion != XR_LOADER_INFO_STRUCT_VERSION ||
            loaderInfo->structSize != sizeof(XrNegotiateLoaderInfo))
            return IB_FAIL(XR_ERROR_INITIALIZATION_FAILED, "malformed XrNegotiateLoaderInfo");
        if (!request || request->structType != XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST ||
            request->structVersion != XR_API_LAYER_INFO_STRUCT_VERSION ||
            request->structSize != sizeof(XrNegotiateApiLayerRequest))
            return IB_FAIL(XR_ERROR_INITIALIZATION_FAILED, "malformed XrNegotiateApiLayerRequest");
        if (!layerName || std::strcmp(layerName, kLayerName) != 0)
            return IB_FAIL(XR_ERROR_INITIALIZATION_FAILED, "asked for another layer's name");
        if (loaderInfo->minInterfaceVersion > XR_CURRENT_LOADER_API_LAYER_VERSION ||
            loaderInfo->maxInterfaceVersion < XR_CURRENT_LOADER_API_LAYER_VERSION ||
            loaderInfo->minApiVersion > XR_CURRENT_API_VERSION || loaderInfo->maxApiVersion < XR_MAKE_VERSION(1, 0, 0))
            return IB_FAIL(XR_ERROR_INITIALIZATION_FAILED, "no interface/API version in common with the loader");
        request->layerInterfaceVersion = XR_CURRENT_LOADER_API_LAYER_VERSION;
        request->layerApiVersion = XR_CURRENT_API_VERSION;
        request->getInstanceProcAddr = layer_xrGetInstanceProcAddr;
        request->createApiLayerInstance = layer_xrCreateApiLayerInstance;
        return XR_SUCCESS;
    });
}
}
