// The loader's part for tests that compile the layer's sources into their own binary
// (layer_hot_path_tests, layer_threads_tests, fuzz_layer): the loader info it negotiates with,
// the negotiation with the layer, and the create info that hands the layer its next
// xrGetInstanceProcAddr and xrCreateApiLayerInstance. Header only (the fuzz build has no test
// support library).
#pragma once
#include <openxr/openxr.h>

#include <cstring>

#include "xr/loader_interfaces.h"

extern "C" XrResult XRAPI_CALL xrNegotiateLoaderApiLayerInterface(const XrNegotiateLoaderInfo*, const char*,
                                                                  XrNegotiateApiLayerRequest*);

namespace testing_support {

inline constexpr const char* kLayerName = "XR_APILAYER_INTENTBODY_full_body";

// What the loader of OpenXR 1.0 tells a layer or runtime it negotiates with (also for tests that
// negotiate with the mock runtime directly).
inline XrNegotiateLoaderInfo loader_info() {
    return {XR_LOADER_INTERFACE_STRUCT_LOADER_INFO, XR_LOADER_INFO_STRUCT_VERSION, sizeof(XrNegotiateLoaderInfo), 1, 1,
            XR_MAKE_VERSION(1, 0, 0), XR_CURRENT_API_VERSION};
}

// Negotiates with the layer under `name` as the loader does; on success *req holds its
// getInstanceProcAddr and createApiLayerInstance.
inline XrResult negotiate_layer(XrNegotiateApiLayerRequest* req, const char* name = kLayerName) {
    const XrNegotiateLoaderInfo li = loader_info();
    *req = {XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST, XR_API_LAYER_INFO_STRUCT_VERSION,
            sizeof(XrNegotiateApiLayerRequest)};
    return xrNegotiateLoaderApiLayerInterface(&li, name, req);
}

// The XrApiLayerCreateInfo the loader passes to the layer's createApiLayerInstance, its next layer
// being (next_gipa, next_create). `info` points into the object: not copyable.
struct LayerCreateChain {
    XrApiLayerNextInfo next{XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO, XR_API_LAYER_NEXT_INFO_STRUCT_VERSION,
                            sizeof(XrApiLayerNextInfo)};
    XrApiLayerCreateInfo info{XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO, XR_API_LAYER_CREATE_INFO_STRUCT_VERSION,
                              sizeof(XrApiLayerCreateInfo)};

    LayerCreateChain(PFN_xrGetInstanceProcAddr next_gipa, PFN_xrCreateApiLayerInstance next_create) {
        std::strcpy(next.layerName, kLayerName);
        next.nextGetInstanceProcAddr = next_gipa;
        next.nextCreateApiLayerInstance = next_create;
        info.nextInfo = &next;
    }
    LayerCreateChain(const LayerCreateChain&) = delete;
    LayerCreateChain& operator=(const LayerCreateChain&) = delete;
};

}  // namespace testing_support
