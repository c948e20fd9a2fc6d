// Every entry point the mock runtime implements (its xrGetInstanceProcAddr table is built from
// these lists).
#pragma once
#include <openxr/openxr.h>
#ifdef MOCK_HAS_VULKAN
#include <vulkan/vulkan.h>
// clang-format off
#include <openxr/openxr_platform.h>
// clang-format on
#endif

#include "xr/core_functions.h"
#include "mock_state.h"

// The core list is the one the layer's dispatch table uses (a plain list of OpenXR 1.0 names, no
// layer logic); a runtime also answers xrCreateInstance.
#define MOCK_CORE_FUNCTIONS(_) _(xrCreateInstance) INTENTBODY_CORE_FUNCTIONS(_)

#ifdef MOCK_HAS_VULKAN
#define MOCK_EXTENSION_FUNCTIONS(_)                                     \
    _(xrGetVulkanInstanceExtensionsKHR, "XR_KHR_vulkan_enable")         \
    _(xrGetVulkanDeviceExtensionsKHR, "XR_KHR_vulkan_enable")           \
    _(xrGetVulkanGraphicsDeviceKHR, "XR_KHR_vulkan_enable")             \
    _(xrGetVulkanGraphicsRequirementsKHR, "XR_KHR_vulkan_enable")       \
    _(xrCreateVulkanInstanceKHR, "XR_KHR_vulkan_enable2")               \
    _(xrCreateVulkanDeviceKHR, "XR_KHR_vulkan_enable2")                 \
    _(xrGetVulkanGraphicsDevice2KHR, "XR_KHR_vulkan_enable2")           \
    _(xrGetVulkanGraphicsRequirements2KHR, "XR_KHR_vulkan_enable2")
#else
#define MOCK_EXTENSION_FUNCTIONS(_)
#endif

// The runtime's one export, xrNegotiateLoaderRuntimeInterface (ELF: with mock_runtime.map).
#if defined(_WIN32)
#define MOCK_EXPORT __declspec(dllexport)
#else
#define MOCK_EXPORT __attribute__((visibility("default")))
#endif

namespace mock {

XrResult XRAPI_CALL mock_xrGetInstanceProcAddr(XrInstance, const char*, PFN_xrVoidFunction*);
XrResult XRAPI_CALL mock_xrEnumerateApiLayerProperties(uint32_t, uint32_t*, XrApiLayerProperties*);
XrResult XRAPI_CALL mock_xrEnumerateInstanceExtensionProperties(const char*, uint32_t, uint32_t*, XrExtensionProperties*);
XrResult XRAPI_CALL mock_xrCreateInstance(const XrInstanceCreateInfo*, XrInstance*);
XrResult XRAPI_CALL mock_xrDestroyInstance(XrInstance);
XrResult XRAPI_CALL mock_xrGetInstanceProperties(XrInstance, XrInstanceProperties*);
XrResult XRAPI_CALL mock_xrPollEvent(XrInstance, XrEventDataBuffer*);
XrResult XRAPI_CALL mock_xrResultToString(XrInstance, XrResult, char[XR_MAX_RESULT_STRING_SIZE]);
XrResult XRAPI_CALL mock_xrStructureTypeToString(XrInstance, XrStructureType, char[XR_MAX_STRUCTURE_NAME_SIZE]);
XrResult XRAPI_CALL mock_xrGetSystem(XrInstance, const XrSystemGetInfo*, XrSystemId*);
XrResult XRAPI_CALL mock_xrGetSystemProperties(XrInstance, XrSystemId, XrSystemProperties*);
XrResult XRAPI_CALL mock_xrEnumerateEnvironmentBlendModes(XrInstance, XrSystemId, XrViewConfigurationType, uint32_t,
                                                         uint32_t*, XrEnvironmentBlendMode*);
XrResult XRAPI_CALL mock_xrCreateSession(XrInstance, const XrSessionCreateInfo*, XrSession*);
XrResult XRAPI_CALL mock_xrDestroySession(XrSession);
XrResult XRAPI_CALL mock_xrEnumerateReferenceSpaces(XrSession, uint32_t, uint32_t*, XrReferenceSpaceType*);
XrResult XRAPI_CALL mock_xrCreateReferenceSpace(XrSession, const XrReferenceSpaceCreateInfo*, XrSpace*);
XrResult XRAPI_CALL mock_xrGetReferenceSpaceBoundsRect(XrSession, XrReferenceSpaceType, XrExtent2Df*);
XrResult XRAPI_CALL mock_xrCreateActionSpace(XrSession, const XrActionSpaceCreateInfo*, XrSpace*);
XrResult XRAPI_CALL mock_xrLocateSpace(XrSpace, XrSpace, XrTime, XrSpaceLocation*);
XrResult XRAPI_CALL mock_xrDestroySpace(XrSpace);
XrResult XRAPI_CALL mock_xrEnumerateViewConfigurations(XrInstance, XrSystemId, uint32_t, uint32_t*, XrViewConfigurationType*);
XrResult XRAPI_CALL mock_xrGetViewConfigurationProperties(XrInstance, XrSystemId, XrViewConfigurationType,
                                                         XrViewConfigurationProperties*);
XrResult XRAPI_CALL mock_xrEnumerateViewConfigurationViews(XrInstance, XrSystemId, XrViewConfigurationType, uint32_t,
                                                          uint32_t*, XrViewConfigurationView*);
XrResult XRAPI_CALL mock_xrEnumerateSwapchainFormats(XrSession, uint32_t, uint32_t*, int64_t*);
XrResult XRAPI_CALL mock_xrCreateSwapchain(XrSession, const XrSwapchainCreateInfo*, XrSwapchain*);
XrResult XRAPI_CALL mock_xrDestroySwapchain(XrSwapchain);
XrResult XRAPI_CALL mock_xrEnumerateSwapchainImages(XrSwapchain, uint32_t, uint32_t*, XrSwapchainImageBaseHeader*);
XrResult XRAPI_CALL mock_xrAcquireSwapchainImage(XrSwapchain, const XrSwapchainImageAcquireInfo*, uint32_t*);
XrResult XRAPI_CALL mock_xrWaitSwapchainImage(XrSwapchain, const XrSwapchainImageWaitInfo*);
XrResult XRAPI_CALL mock_xrReleaseSwapchainImage(XrSwapchain, const XrSwapchainImageReleaseInfo*);
XrResult XRAPI_CALL mock_xrBeginSession(XrSession, const XrSessionBeginInfo*);
XrResult XRAPI_CALL mock_xrEndSession(XrSession);
XrResult XRAPI_CALL mock_xrRequestExitSession(XrSession);
XrResult XRAPI_CALL mock_xrWaitFrame(XrSession, const XrFrameWaitInfo*, XrFrameState*);
XrResult XRAPI_CALL mock_xrBeginFrame(XrSession, const XrFrameBeginInfo*);
XrResult XRAPI_CALL mock_xrEndFrame(XrSession, const XrFrameEndInfo*);
XrResult XRAPI_CALL mock_xrLocateViews(XrSession, const XrViewLocateInfo*, XrViewState*, uint32_t, uint32_t*, XrView*);
XrResult XRAPI_CALL mock_xrStringToPath(XrInstance, const char*, XrPath*);
XrResult XRAPI_CALL mock_xrPathToString(XrInstance, XrPath, uint32_t, uint32_t*, char*);
XrResult XRAPI_CALL mock_xrCreateActionSet(XrInstance, const XrActionSetCreateInfo*, XrActionSet*);
XrResult XRAPI_CALL mock_xrDestroyActionSet(XrActionSet);
XrResult XRAPI_CALL mock_xrCreateAction(XrActionSet, const XrActionCreateInfo*, XrAction*);
XrResult XRAPI_CALL mock_xrDestroyAction(XrAction);
XrResult XRAPI_CALL mock_xrSuggestInteractionProfileBindings(XrInstance, const XrInteractionProfileSuggestedBinding*);
XrResult XRAPI_CALL mock_xrAttachSessionActionSets(XrSession, const XrSessionActionSetsAttachInfo*);
XrResult XRAPI_CALL mock_xrGetCurrentInteractionProfile(XrSession, XrPath, XrInteractionProfileState*);
XrResult XRAPI_CALL mock_xrGetActionStateBoolean(XrSession, const XrActionStateGetInfo*, XrActionStateBoolean*);
XrResult XRAPI_CALL mock_xrGetActionStateFloat(XrSession, const XrActionStateGetInfo*, XrActionStateFloat*);
XrResult XRAPI_CALL mock_xrGetActionStateVector2f(XrSession, const XrActionStateGetInfo*, XrActionStateVector2f*);
XrResult XRAPI_CALL mock_xrGetActionStatePose(XrSession, const XrActionStateGetInfo*, XrActionStatePose*);
XrResult XRAPI_CALL mock_xrSyncActions(XrSession, const XrActionsSyncInfo*);
XrResult XRAPI_CALL mock_xrEnumerateBoundSourcesForAction(XrSession, const XrBoundSourcesForActionEnumerateInfo*, uint32_t,
                                                         uint32_t*, XrPath*);
XrResult XRAPI_CALL mock_xrGetInputSourceLocalizedName(XrSession, const XrInputSourceLocalizedNameGetInfo*, uint32_t,
                                                      uint32_t*, char*);
XrResult XRAPI_CALL mock_xrApplyHapticFeedback(XrSession, const XrHapticActionInfo*, const XrHapticBaseHeader*);
XrResult XRAPI_CALL mock_xrStopHapticFeedback(XrSession, const XrHapticActionInfo*);

#ifdef MOCK_HAS_VULKAN
XrResult XRAPI_CALL mock_xrGetVulkanInstanceExtensionsKHR(XrInstance, XrSystemId, uint32_t, uint32_t*, char*);
XrResult XRAPI_CALL mock_xrGetVulkanDeviceExtensionsKHR(XrInstance, XrSystemId, uint32_t, uint32_t*, char*);
XrResult XRAPI_CALL mock_xrGetVulkanGraphicsDeviceKHR(XrInstance, XrSystemId, VkInstance, VkPhysicalDevice*);
XrResult XRAPI_CALL mock_xrGetVulkanGraphicsRequirementsKHR(XrInstance, XrSystemId, XrGraphicsRequirementsVulkanKHR*);
XrResult XRAPI_CALL mock_xrCreateVulkanInstanceKHR(XrInstance, const XrVulkanInstanceCreateInfoKHR*, VkInstance*, VkResult*);
XrResult XRAPI_CALL mock_xrCreateVulkanDeviceKHR(XrInstance, const XrVulkanDeviceCreateInfoKHR*, VkDevice*, VkResult*);
XrResult XRAPI_CALL mock_xrGetVulkanGraphicsDevice2KHR(XrInstance, const XrVulkanGraphicsDeviceGetInfoKHR*, VkPhysicalDevice*);
XrResult XRAPI_CALL mock_xrGetVulkanGraphicsRequirements2KHR(XrInstance, XrSystemId, XrGraphicsRequirementsVulkanKHR*);
#endif

// Frees a session's children and the session (instance destroy / session destroy).
void destroy_session_objects(Session& s);
void destroy_action_set_objects(ActionSet* set);
// The current interaction profile is chosen at attach (mock_actions.cpp).
void choose_interaction_profile(Session& s);
// Pose of an action space's source in the world at `time`; false when not bound/valid.
bool action_pose_in_world(const Session& s, const Action& a, XrPath subaction, XrTime time, XrPosef* out);

// Body-tracking properties struct of XR_FB_body_tracking (not in the 1.0.20 headers).
constexpr XrStructureType kTypeSystemBodyTrackingPropertiesFB = XrStructureType(1000076004);
struct SystemBodyTrackingPropertiesFB {
    XrStructureType type;
    void* next;
    XrBool32 supportsBodyTracking;
};

}  // namespace mock
