// Input injection: the layer's own action set with a grip-pose action for each hand, merged into
// the app's binding suggestions, attach and sync, so head and hands are tracked in any app
// without changing what the app itself sees.
#include <array>
#include <cstring>
#include <vector>

#include "layer/api.h"
#include "layer/entry_point.h"
#include "layer/actions.h"
#include "layer/instance.h"
#include "layer/session.h"

namespace intentbody::layer {
namespace {

// Profiles the layer suggests itself when the app suggests none (all have grip/pose).
constexpr const char* kCommonProfiles[] = {
    "/interaction_profiles/khr/simple_controller", "/interaction_profiles/oculus/touch_controller",
    "/interaction_profiles/valve/index_controller", "/interaction_profiles/htc/vive_controller",
    "/interaction_profiles/microsoft/motion_controller"};
constexpr uint32_t kMaxInlineSets = 16;  // app action sets handled without allocating

XrPath to_path(InstanceState& inst, const char* s) {
    XrPath p = XR_NULL_PATH;
    inst.next.xrStringToPath(inst.handle, s, &p);
    return p;
}

void layer_grip_bindings(InstanceState& inst, XrActionSuggestedBinding out[2]) {
    out[0] = {inst.grip_action, to_path(inst, "/user/hand/left/input/grip/pose")};
    out[1] = {inst.grip_action, to_path(inst, "/user/hand/right/input/grip/pose")};
}

// The app suggested nothing: suggest the common profiles so the runtime binds our grips. Only
// then: suggesting a profile the app did not could make a runtime pick that profile, leaving
// the app's actions unbound.
void suggest_common_profiles(InstanceState& inst) {
    // Under the instance's lock: sessions of one instance may attach on different threads at once,
    // and the app may suggest bindings meanwhile (app_profiles).
    std::lock_guard<std::mutex> lock(inst.actions_mutex);
    if (inst.common_profiles_suggested || !inst.app_profiles.empty()) return;
    inst.common_profiles_suggested = true;
    XrActionSuggestedBinding b[2];
    layer_grip_bindings(inst, b);
    for (const char* profile : kCommonProfiles) {
        XrInteractionProfileSuggestedBinding sb{XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING};
        sb.interactionProfile = to_path(inst, profile);
        sb.countSuggestedBindings = 2;
        sb.suggestedBindings = b;
        const XrResult r = inst.next.xrSuggestInteractionProfileBindings(inst.handle, &sb);
        if (XR_FAILED(r)) IB_DEBUG("runtime refused the layer's bindings for %s (%d)", profile, r);
    }
}

void create_hand_spaces(SessionState& s) {
    InstanceState& inst = *s.instance;
    for (auto [path, out] : {std::pair{inst.left_hand, &s.left_space}, std::pair{inst.right_hand, &s.right_space}}) {
        if (out->load(std::memory_order_relaxed) != XR_NULL_HANDLE) continue;
        XrActionSpaceCreateInfo ci{XR_TYPE_ACTION_SPACE_CREATE_INFO};
        ci.action = inst.grip_action;
        ci.subactionPath = path;
        ci.poseInActionSpace = {{0, 0, 0, 1}, {0, 0, 0}};
        XrSpace space = XR_NULL_HANDLE;
        if (XR_FAILED(inst.next.xrCreateActionSpace(s.handle, &ci, &space))) {
            space = XR_NULL_HANDLE;
            IB_ERROR("could not create the layer's hand space; that hand is not tracked");
        }
        out->store(space, std::memory_order_release);  // published whole: a sampler on another thread reads it
    }
}

}  // namespace

XrResult XRAPI_CALL layer_xrSuggestInteractionProfileBindings(XrInstance instance,
                                                             const XrInteractionProfileSuggestedBinding* sb) {
    return guarded("xrSuggestInteractionProfileBindings", [&]() -> XrResult {
        InstanceState* inst = find_instance(instance);
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        auto& down = inst->next.xrSuggestInteractionProfileBindings;
        // Verify as the runtime would before changing the call: a call the runtime must refuse
        // (no bindings included) goes down unchanged, so the app gets the runtime's own answer.
        if (!sb || sb->type != XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING || !ensure_layer_actions(*inst) ||
            sb->countSuggestedBindings == 0 || !sb->suggestedBindings)
            return down(instance, sb);
        std::vector<XrActionSuggestedBinding> merged(sb->suggestedBindings,
                                                     sb->suggestedBindings + sb->countSuggestedBindings);
        XrActionSuggestedBinding ours[2];
        layer_grip_bindings(*inst, ours);
        merged.insert(merged.end(), ours, ours + 2);
        XrInteractionProfileSuggestedBinding copy = *sb;
        copy.countSuggestedBindings = static_cast<uint32_t>(merged.size());
        copy.suggestedBindings = merged.data();
        XrResult res = down(instance, &copy);
        if (XR_FAILED(res)) {
            // Our grips may be what the runtime refused (a profile without grip/pose): the app
            // gets exactly the result of its own call.
            res = down(instance, sb);
            if (XR_SUCCEEDED(res)) IB_WARN("the runtime refused the layer's grip bindings for one profile; hands may not be tracked");
        }
        if (XR_SUCCEEDED(res)) {
            std::lock_guard<std::mutex> lock(inst->actions_mutex);
            inst->app_profiles.insert(sb->interactionProfile);
        }
        return res;
    });
}

XrResult XRAPI_CALL layer_xrAttachSessionActionSets(XrSession session, const XrSessionActionSetsAttachInfo* info) {
    return guarded("xrAttachSessionActionSets", [&]() -> XrResult {
        SessionState* s = find_session(session);
        InstanceState* inst = s ? s->instance : first_instance();
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        auto& down = inst->next.xrAttachSessionActionSets;
        // As for suggestions: an attach the runtime must refuse (no sets) goes down unchanged and
        // does not count as the session's attach.
        if (!s || !info || info->type != XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO || inst->action_set == XR_NULL_HANDLE ||
            info->countActionSets == 0 || !info->actionSets)
            return down(session, info);
        if (s->attached) {
            IB_ERROR("the app attaches action sets after the layer attached its own (the app did not attach within "
                     "the first frames); the runtime will refuse the app's call");
            return down(session, info);
        }
        suggest_common_profiles(*inst);
        std::vector<XrActionSet> sets(info->actionSets, info->actionSets + info->countActionSets);
        sets.push_back(inst->action_set);
        XrSessionActionSetsAttachInfo copy = *info;
        copy.countActionSets = static_cast<uint32_t>(sets.size());
        copy.actionSets = sets.data();
        XrResult res = down(session, &copy);
        if (XR_FAILED(res)) {
            res = down(session, info);
            if (XR_SUCCEEDED(res)) s->attached = true;
            return res;
        }
        s->attached = true;
        create_hand_spaces(*s);  // before layer_set_attached: a sync on another thread then sees the spaces
        s->layer_set_attached = true;
        return res;
    });
}

XrResult XRAPI_CALL layer_xrSyncActions(XrSession session, const XrActionsSyncInfo* info) {
    return guarded("xrSyncActions", [&]() -> XrResult {
        SessionState* s = find_session(session);
        InstanceState* inst = s ? s->instance : first_instance();
        if (!inst) return XR_ERROR_HANDLE_INVALID;
        auto& down = inst->next.xrSyncActions;
        if (!s || !s->layer_set_attached || !info || info->type != XR_TYPE_ACTIONS_SYNC_INFO ||
            (info->countActiveActionSets > 0 && !info->activeActionSets))
            return down(session, info);
        // Per-frame path: no allocation for the usual handful of sets.
        std::array<XrActiveActionSet, kMaxInlineSets + 1> inline_sets;
        std::vector<XrActiveActionSet> heap_sets;
        const uint32_t n = info->countActiveActionSets;
        XrActiveActionSet* sets = inline_sets.data();
        if (n > kMaxInlineSets) {
            heap_sets.resize(n + 1);
            sets = heap_sets.data();
        }
        if (n) std::memcpy(sets, info->activeActionSets, n * sizeof(XrActiveActionSet));
        sets[n] = {inst->action_set, XR_NULL_PATH};
        XrActionsSyncInfo copy = *info;
        copy.countActiveActionSets = n + 1;
        copy.activeActionSets = sets;
        XrResult res = down(session, &copy);
        static LogLimiter sync_log(8);
        if (XR_FAILED(res)) {
            res = down(session, info);  // the app's own call decides its result
            // Not counted as the app's sync: after a few frames xrWaitFrame samples instead.
            note_call_result(s->sync_failing, sync_log, "xrSyncActions", res,
                             "head and hands are sampled at xrWaitFrame meanwhile");
            return res;
        }
        note_call_result(s->sync_failing, sync_log, "xrSyncActions", res, "");
        s->last_app_sync_frame.store(s->frames.load(std::memory_order_relaxed), std::memory_order_relaxed);
        s->app_ever_synced.store(true, std::memory_order_relaxed);
        sample_tracking(*s, s->predicted_time.load(std::memory_order_relaxed));
        return res;
    });
}

bool ensure_layer_actions(InstanceState& inst) {
    std::lock_guard<std::mutex> lock(inst.actions_mutex);
    if (inst.action_set != XR_NULL_HANDLE) return inst.grip_action != XR_NULL_HANDLE;
    inst.left_hand = to_path(inst, "/user/hand/left");
    inst.right_hand = to_path(inst, "/user/hand/right");
    XrActionSetCreateInfo sci{XR_TYPE_ACTION_SET_CREATE_INFO};
    std::strcpy(sci.actionSetName, "intentbody_layer_tracking");
    std::strcpy(sci.localizedActionSetName, "IntentBody body tracking (layer)");
    sci.priority = 0;
    if (XR_FAILED(inst.next.xrCreateActionSet(inst.handle, &sci, &inst.action_set))) {
        inst.action_set = XR_NULL_HANDLE;
        IB_ERROR("could not create the layer's action set; hands are not tracked");
        return false;
    }
    XrActionCreateInfo aci{XR_TYPE_ACTION_CREATE_INFO};
    std::strcpy(aci.actionName, "intentbody_grip_pose");
    std::strcpy(aci.localizedActionName, "IntentBody grip pose");
    aci.actionType = XR_ACTION_TYPE_POSE_INPUT;
    const XrPath hands[2] = {inst.left_hand, inst.right_hand};
    aci.countSubactionPaths = 2;
    aci.subactionPaths = hands;
    if (XR_FAILED(inst.next.xrCreateAction(inst.action_set, &aci, &inst.grip_action))) {
        inst.grip_action = XR_NULL_HANDLE;
        IB_ERROR("could not create the layer's grip action; hands are not tracked");
        return false;
    }
    return true;
}

void attach_layer_set_alone(SessionState& s) {
    InstanceState& inst = *s.instance;
    // Tried once per session, whatever happens: when the layer's action set cannot be created,
    // retrying here would call the runtime (and log) on every frame of the app.
    if (s.attached.exchange(true)) return;
    if (!ensure_layer_actions(inst)) return;
    suggest_common_profiles(inst);
    XrSessionActionSetsAttachInfo ai{XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO};
    ai.countActionSets = 1;
    ai.actionSets = &inst.action_set;
    if (XR_FAILED(inst.next.xrAttachSessionActionSets(s.handle, &ai))) {
        IB_WARN("could not attach the layer's action set; hands are not tracked in this session");
        return;
    }
    create_hand_spaces(s);  // before layer_set_attached (see layer_xrAttachSessionActionSets)
    s.layer_set_attached = true;
    IB_INFO("the app attached no action sets; the layer attached its own to track the hands");
}

void sync_layer_set_alone(SessionState& s) {
    if (!s.layer_set_attached) return;
    const XrActiveActionSet active{s.instance->action_set, XR_NULL_PATH};
    XrActionsSyncInfo si{XR_TYPE_ACTIONS_SYNC_INFO};
    si.countActiveActionSets = 1;
    si.activeActionSets = &active;
    s.instance->next.xrSyncActions(s.handle, &si);
}

}  // namespace intentbody::layer
