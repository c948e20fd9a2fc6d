// XR_KHR_vulkan_enable and XR_KHR_vulkan_enable2 for the mock: graphics requirements, instance
// and device creation through the app's loader, swapchains of VkImages made in the app's device,
// acquire/wait/release bookkeeping, and strict xrEndFrame validation of projection layers.
// Nothing is composited; the images are only checked for correct use.
#include <vulkan/vulkan.h>
// clang-format off
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>
// clang-format on

#include <cstring>
#include <deque>

#include "mock_api.h"
#include "mock_pose.h"

namespace mock {

struct Swapchain : Object {
    Swapchain() : Object(Tag::Swapchain) {}
    Session* session = nullptr;
    XrSwapchainCreateInfo info{};
    std::vector<VkImage> images;
    std::vector<VkDeviceMemory> memory;
    std::deque<uint32_t> acquired;  // acquired, not yet released, in acquire order
    bool waited = false;            // the oldest acquired image has been waited on
    uint32_t next_index = 0;
    bool released_since_end_frame = false;
};

namespace {

struct VulkanBinding {
    VkInstance instance;
    VkPhysicalDevice physical;
    VkDevice device;
    uint32_t queue_family, queue_index;
};

VulkanBinding* binding_of(Session& s) { return static_cast<VulkanBinding*>(s.graphics); }

const int64_t kFormats[] = {VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_UNORM,
                            VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT};

bool is_depth(int64_t f) { return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D24_UNORM_S8_UINT; }

void destroy_swapchain(Swapchain* sc) {
    if (VulkanBinding* b = binding_of(*sc->session)) {
        for (VkImage img : sc->images) vkDestroyImage(b->device, img, nullptr);
        for (VkDeviceMemory m : sc->memory) vkFreeMemory(b->device, m, nullptr);
    }
    sc->session->swapchains.erase(sc);
    unregister_object(sc);
    delete sc;
}

Swapchain* swapchain_of(XrSwapchain h) { return get<Swapchain>(h, Tag::Swapchain); }

XrResult requirements(const char* fn, XrInstance instance, XrSystemId system, XrGraphicsRequirementsVulkanKHR* req) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(fn, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != 1) return reject(fn, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (!req || req->type != XR_TYPE_GRAPHICS_REQUIREMENTS_VULKAN_KHR)
        return reject(fn, XR_ERROR_VALIDATION_FAILURE, "graphicsRequirements null or wrong structure type");
    req->minApiVersionSupported = XR_MAKE_VERSION(1, 0, 0);
    req->maxApiVersionSupported = XR_MAKE_VERSION(1, 3, 0);
    inst->graphics_requirements_called = true;
    return XR_SUCCESS;
}

XrResult pick_device(const char* fn, Instance& inst, VkInstance vk, VkPhysicalDevice* out) {
    if (vk == VK_NULL_HANDLE || !out) return reject(fn, XR_ERROR_VALIDATION_FAILURE, "null VkInstance or output");
    uint32_t n = 0;
    if (vkEnumeratePhysicalDevices(vk, &n, nullptr) != VK_SUCCESS || n == 0)
        return reject(fn, XR_ERROR_RUNTIME_FAILURE, "no Vulkan physical device (is mesa-vulkan-drivers installed?)");
    std::vector<VkPhysicalDevice> devs(n);
    vkEnumeratePhysicalDevices(vk, &n, devs.data());
    *out = devs[0];
    inst.graphics_device = devs[0];
    return XR_SUCCESS;
}

uint32_t memory_type(VkPhysicalDevice pd, uint32_t bits) {
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(pd, &props);
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) return i;
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if (bits & (1u << i)) return i;
    return UINT32_MAX;
}

}  // namespace

// ---------------------------------------------------------------- XR_KHR_vulkan_enable
static XrResult string_out(const char* s, uint32_t capacity, uint32_t* count, char* buffer, const char* fn) {
    if (!count) return reject(fn, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = uint32_t(std::strlen(s) + 1);
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < *count) return reject(fn, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    std::memcpy(buffer, s, *count);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetVulkanInstanceExtensionsKHR(XrInstance instance, XrSystemId system, uint32_t capacity,
                                                         uint32_t* count, char* buffer) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    return string_out("", capacity, count, buffer, __func__);
}

XrResult XRAPI_CALL mock_xrGetVulkanDeviceExtensionsKHR(XrInstance instance, XrSystemId system, uint32_t capacity,
                                                       uint32_t* count, char* buffer) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    return string_out("", capacity, count, buffer, __func__);
}

XrResult XRAPI_CALL mock_xrGetVulkanGraphicsDeviceKHR(XrInstance instance, XrSystemId system, VkInstance vk,
                                                     VkPhysicalDevice* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (system != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    return pick_device(__func__, *inst, vk, out);
}

XrResult XRAPI_CALL mock_xrGetVulkanGraphicsRequirementsKHR(XrInstance instance, XrSystemId system,
                                                           XrGraphicsRequirementsVulkanKHR* req) {
    return requirements(__func__, instance, system, req);
}

// ---------------------------------------------------------------- XR_KHR_vulkan_enable2
XrResult XRAPI_CALL mock_xrGetVulkanGraphicsRequirements2KHR(XrInstance instance, XrSystemId system,
                                                            XrGraphicsRequirementsVulkanKHR* req) {
    return requirements(__func__, instance, system, req);
}

XrResult XRAPI_CALL mock_xrCreateVulkanInstanceKHR(XrInstance instance, const XrVulkanInstanceCreateInfoKHR* ci,
                                                  VkInstance* out, VkResult* vk_result) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    if (!get<Instance>(instance, Tag::Instance)) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!ci || ci->type != XR_TYPE_VULKAN_INSTANCE_CREATE_INFO_KHR || !out || !vk_result || !ci->pfnGetInstanceProcAddr ||
        !ci->vulkanCreateInfo)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (ci->systemId != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (ci->createFlags != 0) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "createFlags must be 0");
    auto create = reinterpret_cast<PFN_vkCreateInstance>(ci->pfnGetInstanceProcAddr(VK_NULL_HANDLE, "vkCreateInstance"));
    if (!create) return reject(__func__, XR_ERROR_RUNTIME_FAILURE, "vkCreateInstance not found");
    *vk_result = create(ci->vulkanCreateInfo, ci->vulkanAllocator, out);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetVulkanGraphicsDevice2KHR(XrInstance instance, const XrVulkanGraphicsDeviceGetInfoKHR* gi,
                                                      VkPhysicalDevice* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!gi || gi->type != XR_TYPE_VULKAN_GRAPHICS_DEVICE_GET_INFO_KHR)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (gi->systemId != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    return pick_device(__func__, *inst, gi->vulkanInstance, out);
}

XrResult XRAPI_CALL mock_xrCreateVulkanDeviceKHR(XrInstance instance, const XrVulkanDeviceCreateInfoKHR* ci, VkDevice* out,
                                                VkResult* vk_result) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!ci || ci->type != XR_TYPE_VULKAN_DEVICE_CREATE_INFO_KHR || !out || !vk_result || !ci->pfnGetInstanceProcAddr ||
        !ci->vulkanCreateInfo)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (ci->systemId != 1) return reject(__func__, XR_ERROR_SYSTEM_INVALID, "systemId");
    if (ci->vulkanPhysicalDevice != inst->graphics_device)
        return reject(__func__, XR_ERROR_GRAPHICS_DEVICE_INVALID, "not the physical device xrGetVulkanGraphicsDevice2KHR named");
    *vk_result = vkCreateDevice(ci->vulkanPhysicalDevice, ci->vulkanCreateInfo, ci->vulkanAllocator, out);
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- session binding
XrResult graphics_bind_session(Session& s, const XrSessionCreateInfo* info, bool* out_handled) {
    *out_handled = false;
    for (auto* n = static_cast<const XrBaseInStructure*>(info->next); n; n = n->next) {
        if (n->type != XR_TYPE_GRAPHICS_BINDING_VULKAN_KHR)
            return reject("xrCreateSession", XR_ERROR_GRAPHICS_DEVICE_INVALID,
                          "unsupported structure " + std::to_string(int(n->type)) + " in the next chain");
        if (!s.instance->has("XR_KHR_vulkan_enable") && !s.instance->has("XR_KHR_vulkan_enable2"))
            return reject("xrCreateSession", XR_ERROR_GRAPHICS_DEVICE_INVALID, "Vulkan binding without a Vulkan extension enabled");
        if (!s.instance->graphics_requirements_called)
            return reject("xrCreateSession", XR_ERROR_GRAPHICS_REQUIREMENTS_CALL_MISSING,
                          "xrGetVulkanGraphicsRequirements(2)KHR was not called");
        const auto* b = reinterpret_cast<const XrGraphicsBindingVulkanKHR*>(n);
        if (!b->instance || !b->physicalDevice || !b->device)
            return reject("xrCreateSession", XR_ERROR_GRAPHICS_DEVICE_INVALID, "null Vulkan handle in the binding");
        if (b->physicalDevice != s.instance->graphics_device)
            return reject("xrCreateSession", XR_ERROR_GRAPHICS_DEVICE_INVALID, "not the physical device the runtime named");
        s.graphics = new VulkanBinding{b->instance, b->physicalDevice, b->device, b->queueFamilyIndex, b->queueIndex};
        *out_handled = true;
    }
    return XR_SUCCESS;
}

void graphics_unbind_session(Session& s) {
    while (!s.swapchains.empty()) destroy_swapchain(*s.swapchains.begin());
    delete binding_of(s);
    s.graphics = nullptr;
}

void graphics_release_swapchain(Swapchain* sc) { destroy_swapchain(sc); }

XrResult graphics_check_end_frame(Session& s, const XrFrameEndInfo* info) {
    const char* fn = "xrEndFrame";
    if (info->layerCount && !binding_of(s)) return reject(fn, XR_ERROR_LAYER_INVALID, "a headless session cannot submit layers");
    uint32_t views_total = 0;
    for (uint32_t i = 0; i < info->layerCount; ++i) {
        const XrCompositionLayerBaseHeader* l = info->layers[i];
        const std::string at = "layers[" + std::to_string(i) + "]";
        if (!l) return reject(fn, XR_ERROR_LAYER_INVALID, at + " is null");
        if (l->type != XR_TYPE_COMPOSITION_LAYER_PROJECTION)
            return reject(fn, XR_ERROR_LAYER_INVALID, at + ": only projection layers are supported");
        Space* sp = get<Space>(l->space, Tag::Space);
        if (!sp || sp->session != &s) return reject(fn, XR_ERROR_HANDLE_INVALID, at + ".space");
        const auto* p = reinterpret_cast<const XrCompositionLayerProjection*>(l);
        if (p->viewCount != 2 || !p->views)
            return reject(fn, XR_ERROR_VALIDATION_FAILURE, at + ".viewCount is " + std::to_string(p->viewCount) + ", expected 2");
        for (uint32_t v = 0; v < p->viewCount; ++v) {
            const XrCompositionLayerProjectionView& pv = p->views[v];
            const std::string vat = at + ".views[" + std::to_string(v) + "]";
            if (pv.type != XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW) return reject(fn, XR_ERROR_VALIDATION_FAILURE, vat + ".type");
            if (!pose_finite_unit(pv.pose)) return reject(fn, XR_ERROR_POSE_INVALID, vat + ".pose is not finite/unit");
            Swapchain* sc = swapchain_of(pv.subImage.swapchain);
            if (!sc || sc->session != &s) return reject(fn, XR_ERROR_HANDLE_INVALID, vat + ".subImage.swapchain");
            if (!sc->released_since_end_frame)
                return reject(fn, XR_ERROR_LAYER_INVALID, vat + ": no image of its swapchain was released this frame");
            const XrRect2Di& r = pv.subImage.imageRect;
            if (r.offset.x < 0 || r.offset.y < 0 || r.extent.width <= 0 || r.extent.height <= 0 ||
                uint32_t(r.offset.x + r.extent.width) > sc->info.width || uint32_t(r.offset.y + r.extent.height) > sc->info.height)
                return reject(fn, XR_ERROR_SWAPCHAIN_RECT_INVALID, vat + ".subImage.imageRect outside the swapchain");
            if (pv.subImage.imageArrayIndex >= sc->info.arraySize)
                return reject(fn, XR_ERROR_VALIDATION_FAILURE, vat + ".subImage.imageArrayIndex");
            ++views_total;
        }
    }
    for (Swapchain* sc : s.swapchains) sc->released_since_end_frame = false;
    trace("endframe " + std::to_string(info->displayTime) + " layers " + std::to_string(info->layerCount) + " views " +
          std::to_string(views_total));
    return XR_SUCCESS;
}

// ---------------------------------------------------------------- swapchains
XrResult XRAPI_CALL mock_xrEnumerateSwapchainFormats(XrSession session, uint32_t capacity, uint32_t* count, int64_t* formats) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = get<Session>(session, Tag::Session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    const uint32_t n = binding_of(*s) ? uint32_t(std::size(kFormats)) : 0;
    *count = n;
    if (capacity == 0 || n == 0) return XR_SUCCESS;
    if (capacity < n) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    std::copy(std::begin(kFormats), std::end(kFormats), formats);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrCreateSwapchain(XrSession session, const XrSwapchainCreateInfo* ci, XrSwapchain* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = get<Session>(session, Tag::Session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!ci || !out || ci->type != XR_TYPE_SWAPCHAIN_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    VulkanBinding* b = binding_of(*s);
    if (!b) return reject(__func__, XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED, "headless session");
    if (std::find(std::begin(kFormats), std::end(kFormats), ci->format) == std::end(kFormats))
        return reject(__func__, XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED, "format " + std::to_string(ci->format));
    if (ci->width == 0 || ci->height == 0 || ci->width > 2048 || ci->height > 2048 || ci->arraySize == 0 ||
        ci->mipCount == 0 || ci->faceCount != 1 || ci->sampleCount != 1)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "size/array/mip/face/sample count");
    auto* sc = new Swapchain;
    sc->session = s;
    sc->info = *ci;
    sc->info.next = nullptr;
    VkImageUsageFlags usage = 0;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT) usage |= VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT) usage |= VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_SAMPLED_BIT) usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_TRANSFER_SRC_BIT) usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_TRANSFER_DST_BIT) usage |= VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if (ci->usageFlags & XR_SWAPCHAIN_USAGE_UNORDERED_ACCESS_BIT) usage |= VK_IMAGE_USAGE_STORAGE_BIT;
    if (usage == 0) usage = is_depth(ci->format) ? VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
    for (int i = 0; i < 3; ++i) {
        VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        ii.imageType = VK_IMAGE_TYPE_2D;
        ii.format = VkFormat(ci->format);
        ii.extent = {ci->width, ci->height, 1};
        ii.mipLevels = ci->mipCount;
        ii.arrayLayers = ci->arraySize;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.tiling = VK_IMAGE_TILING_OPTIMAL;
        ii.usage = usage;
        ii.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        VkImage img = VK_NULL_HANDLE;
        VkDeviceMemory mem = VK_NULL_HANDLE;
        bool ok = vkCreateImage(b->device, &ii, nullptr, &img) == VK_SUCCESS;
        if (ok) {
            VkMemoryRequirements req;
            vkGetImageMemoryRequirements(b->device, img, &req);
            VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
            ai.allocationSize = req.size;
            ai.memoryTypeIndex = memory_type(b->physical, req.memoryTypeBits);
            ok = ai.memoryTypeIndex != UINT32_MAX && vkAllocateMemory(b->device, &ai, nullptr, &mem) == VK_SUCCESS &&
                 vkBindImageMemory(b->device, img, mem, 0) == VK_SUCCESS;
        }
        if (img) sc->images.push_back(img);
        if (mem) sc->memory.push_back(mem);
        if (!ok) {
            register_object(sc);
            s->swapchains.insert(sc);
            destroy_swapchain(sc);
            return reject(__func__, XR_ERROR_RUNTIME_FAILURE, "Vulkan image creation failed");
        }
    }
    register_object(sc);
    s->swapchains.insert(sc);
    *out = reinterpret_cast<XrSwapchain>(sc);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroySwapchain(XrSwapchain handle) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Swapchain* sc = swapchain_of(handle);
    if (!sc) return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
    destroy_swapchain(sc);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateSwapchainImages(XrSwapchain handle, uint32_t capacity, uint32_t* count,
                                                   XrSwapchainImageBaseHeader* images) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Swapchain* sc = swapchain_of(handle);
    if (!sc) return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
    if (!count) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "count is null");
    *count = uint32_t(sc->images.size());
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < sc->images.size()) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    auto* out = reinterpret_cast<XrSwapchainImageVulkanKHR*>(images);
    for (size_t i = 0; i < sc->images.size(); ++i) {
        if (out[i].type != XR_TYPE_SWAPCHAIN_IMAGE_VULKAN_KHR)
            return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "images[i].type is not XR_TYPE_SWAPCHAIN_IMAGE_VULKAN_KHR");
        out[i].image = sc->images[i];
    }
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrAcquireSwapchainImage(XrSwapchain handle, const XrSwapchainImageAcquireInfo* info, uint32_t* index) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Swapchain* sc = swapchain_of(handle);
    if (!sc) return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
    if (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "acquireInfo");
    if (!index) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "index is null");
    if (sc->acquired.size() >= sc->images.size()) return reject(__func__, XR_ERROR_CALL_ORDER_INVALID, "every image is acquired");
    *index = sc->next_index;
    sc->acquired.push_back(sc->next_index);
    sc->next_index = (sc->next_index + 1) % uint32_t(sc->images.size());
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrWaitSwapchainImage(XrSwapchain handle, const XrSwapchainImageWaitInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Swapchain* sc = swapchain_of(handle);
    if (!sc) return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
    if (!info || info->type != XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "waitInfo");
    if (sc->acquired.empty() || sc->waited) return reject(__func__, XR_ERROR_CALL_ORDER_INVALID, "no acquired image to wait on");
    sc->waited = true;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrReleaseSwapchainImage(XrSwapchain handle, const XrSwapchainImageReleaseInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Swapchain* sc = swapchain_of(handle);
    if (!sc) return reject(__func__, XR_ERROR_HANDLE_INVALID, "swapchain");
    if (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "releaseInfo");
    if (sc->acquired.empty() || !sc->waited) return reject(__func__, XR_ERROR_CALL_ORDER_INVALID, "no waited image to release");
    sc->acquired.pop_front();
    sc->waited = false;
    sc->released_since_end_frame = true;
    return XR_SUCCESS;
}

}  // namespace mock
