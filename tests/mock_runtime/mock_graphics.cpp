// Graphics bindings of the mock. Without a supported binding in the session create info the
// session is headless (XR_MND_headless): no swapchain formats, and frames carry no layers.
#include "mock_api.h"

namespace mock {

#ifndef MOCK_HAS_VULKAN
XrResult graphics_bind_session(Session&, const XrSessionCreateInfo* info, bool* out_handled) {
    *out_handled = false;
    if (info->next) return reject("xrCreateSession", XR_ERROR_GRAPHICS_DEVICE_INVALID, "this build has no graphics bindings");
    return XR_SUCCESS;
}
void graphics_unbind_session(Session&) {}
XrResult graphics_check_end_frame(Session& s, const XrFrameEndInfo* info) {
    if (info->layerCount) return reject("xrEndFrame", XR_ERROR_LAYER_INVALID, "a headless session cannot submit layers");
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateSwapchainFormats(XrSession session, uint32_t, uint32_t* count, int64_t*) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Session>(session, Tag::Session)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = 0;
    return XR_SUCCESS;
}
XrResult XRAPI_CALL mock_xrCreateSwapchain(XrSession, const XrSwapchainCreateInfo*, XrSwapchain*) {
    return reject(__func__, XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED, "headless session");
}
XrResult XRAPI_CALL mock_xrDestroySwapchain(XrSwapchain) { return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain"); }
XrResult XRAPI_CALL mock_xrEnumerateSwapchainImages(XrSwapchain, uint32_t, uint32_t*, XrSwapchainImageBaseHeader*) {
    return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
}
XrResult XRAPI_CALL mock_xrAcquireSwapchainImage(XrSwapchain, const XrSwapchainImageAcquireInfo*, uint32_t*) {
    return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
}
XrResult XRAPI_CALL mock_xrWaitSwapchainImage(XrSwapchain, const XrSwapchainImageWaitInfo*) {
    return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
}
XrResult XRAPI_CALL mock_xrReleaseSwapchainImage(XrSwapchain, const XrSwapchainImageReleaseInfo*) {
    return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
}
#endif

}  // namespace mock
