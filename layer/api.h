// What the layer is to the loader and the app: its name, the extensions it implements and the
// functions it intercepts.
// Everything that needs these names derives them from this file: the config's allowed extension
// names and their default (config.h, config.cpp), the extension filter at instance creation and
// xrEnumerateInstanceExtensionProperties (instance.cpp), the system-properties structs the layer
// fills (xrGetSystemProperties), and xrGetInstanceProcAddr (find_intercept).
#pragma once
#include <openxr/openxr.h>

#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "xr/body_tracking_ext.h"

namespace intentbody::layer {

// The layer's name in its manifest, checked at negotiation and instance creation.
inline constexpr const char* kLayerName = "XR_APILAYER_INTENTBODY_full_body";

struct LayerExtension {
    const char* name;
    uint32_t spec_version;
    // The XrSystemProperties chain struct the layer fills when it serves this extension (unlinked
    // before the call goes down: strict runtimes and core validation reject unknown structs).
    XrStructureType system_properties;
    // An extension whose functions serve this one: serving this one means serving that one too,
    // when the app enabled it (nullptr = none).
    const char* served_with;
};

// Listed in this order by xrEnumerateInstanceExtensionProperties(layerName = ours).
inline constexpr LayerExtension kLayerExtensions[] = {
    {XR_FB_BODY_TRACKING_EXTENSION_NAME, XR_FB_body_tracking_SPEC_VERSION, XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_FB,
     nullptr},
    {XR_META_BODY_TRACKING_FULL_BODY_EXTENSION_NAME, XR_META_body_tracking_full_body_SPEC_VERSION,
     XR_TYPE_SYSTEM_PROPERTIES_BODY_TRACKING_FULL_BODY_META, XR_FB_BODY_TRACKING_EXTENSION_NAME},
    {XR_HTC_BODY_TRACKING_EXTENSION_NAME, XR_HTC_body_tracking_SPEC_VERSION, XR_TYPE_SYSTEM_BODY_TRACKING_PROPERTIES_HTC,
     nullptr},
};

// The table entry for `name`, or nullptr when the layer does not implement it.
inline const LayerExtension* find_layer_extension(const char* name) {
    for (const LayerExtension& e : kLayerExtensions)
        if (std::strcmp(e.name, name) == 0) return &e;
    return nullptr;
}
inline std::vector<std::string> layer_extension_names() {
    std::vector<std::string> names;
    for (const LayerExtension& e : kLayerExtensions) names.emplace_back(e.name);
    return names;
}

// The intercepted functions: _(function, extension). The extension must be enabled by the app
// and served by the layer for xrGetInstanceProcAddr to return ours (nullptr = core: always ours).
// Each is implemented as layer_<function>, with the signature of PFN_<function>.
#define INTENTBODY_LAYER_INTERCEPTS(_)                                    \
    _(xrGetInstanceProcAddr, nullptr)                                     \
    _(xrDestroyInstance, nullptr)                                         \
    _(xrEnumerateInstanceExtensionProperties, nullptr)                    \
    _(xrGetSystemProperties, nullptr)                                     \
    _(xrCreateSession, nullptr)                                           \
    _(xrDestroySession, nullptr)                                          \
    _(xrSuggestInteractionProfileBindings, nullptr)                       \
    _(xrAttachSessionActionSets, nullptr)                                 \
    _(xrSyncActions, nullptr)                                             \
    _(xrWaitFrame, nullptr)                                               \
    _(xrLocateSpace, nullptr)                                             \
    _(xrCreateBodyTrackerFB, XR_FB_BODY_TRACKING_EXTENSION_NAME)          \
    _(xrDestroyBodyTrackerFB, XR_FB_BODY_TRACKING_EXTENSION_NAME)         \
    _(xrLocateBodyJointsFB, XR_FB_BODY_TRACKING_EXTENSION_NAME)           \
    _(xrGetBodySkeletonFB, XR_FB_BODY_TRACKING_EXTENSION_NAME)            \
    _(xrCreateBodyTrackerHTC, XR_HTC_BODY_TRACKING_EXTENSION_NAME)        \
    _(xrDestroyBodyTrackerHTC, XR_HTC_BODY_TRACKING_EXTENSION_NAME)       \
    _(xrLocateBodyJointsHTC, XR_HTC_BODY_TRACKING_EXTENSION_NAME)         \
    _(xrGetBodySkeletonHTC, XR_HTC_BODY_TRACKING_EXTENSION_NAME)

#define INTENTBODY_DECLARE_INTERCEPT(function, extension) std::remove_pointer_t<PFN_##function> layer_##function;
INTENTBODY_LAYER_INTERCEPTS(INTENTBODY_DECLARE_INTERCEPT)
#undef INTENTBODY_DECLARE_INTERCEPT

// Our function for `name` if the layer intercepts it (nullptr otherwise); sets *out_extension to
// the extension it belongs to (nullptr = core).
PFN_xrVoidFunction find_intercept(const char* name, const char** out_extension);

// Fills a system-properties struct of an extension the layer serves (its `system_properties` type).
void fill_system_properties(XrBaseOutStructure* out);

}  // namespace intentbody::layer
