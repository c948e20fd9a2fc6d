// Actions: sets, actions, suggested bindings for the common profiles, attach, sync, states,
// action spaces. Input values are procedural functions of time (so runs are reproducible); poses
// come from the tracking script.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "mock_api.h"
#include "mock_pose.h"

namespace mock {
namespace {

struct ProfileInfo {
    const char* path;
    std::vector<const char*> both;  // components under /user/hand/{left,right}/
    std::vector<const char*> left_only, right_only;
};

const std::vector<ProfileInfo>& profiles() {
    static const std::vector<ProfileInfo> p = {
        {"/interaction_profiles/khr/simple_controller",
         {"input/select/click", "input/menu/click", "input/grip/pose", "input/aim/pose", "output/haptic"}, {}, {}},
        {"/interaction_profiles/oculus/touch_controller",
         {"input/squeeze/value", "input/trigger/value", "input/trigger/touch", "input/thumbstick", "input/thumbstick/x",
          "input/thumbstick/y", "input/thumbstick/click", "input/thumbstick/touch", "input/thumbrest/touch",
          "input/grip/pose", "input/aim/pose", "output/haptic"},
         {"input/x/click", "input/x/touch", "input/y/click", "input/y/touch", "input/menu/click"},
         {"input/a/click", "input/a/touch", "input/b/click", "input/b/touch", "input/system/click"}},
        {"/interaction_profiles/valve/index_controller",
         {"input/system/click", "input/system/touch", "input/a/click", "input/a/touch", "input/b/click", "input/b/touch",
          "input/squeeze/value", "input/squeeze/force", "input/trigger/click", "input/trigger/value",
          "input/trigger/touch", "input/thumbstick", "input/thumbstick/x", "input/thumbstick/y",
          "input/thumbstick/click", "input/thumbstick/touch", "input/trackpad", "input/trackpad/x", "input/trackpad/y",
          "input/trackpad/force", "input/trackpad/touch", "input/grip/pose", "input/aim/pose", "output/haptic"},
         {}, {}},
        {"/interaction_profiles/htc/vive_controller",
         {"input/system/click", "input/squeeze/click", "input/menu/click", "input/trigger/click", "input/trigger/value",
          "input/trackpad", "input/trackpad/x", "input/trackpad/y", "input/trackpad/click", "input/trackpad/touch",
          "input/grip/pose", "input/aim/pose", "output/haptic"},
         {}, {}},
        {"/interaction_profiles/microsoft/motion_controller",
         {"input/menu/click", "input/squeeze/click", "input/trigger/value", "input/thumbstick", "input/thumbstick/x",
          "input/thumbstick/y", "input/thumbstick/click", "input/trackpad", "input/trackpad/x", "input/trackpad/y",
          "input/trackpad/click", "input/trackpad/touch", "input/grip/pose", "input/aim/pose", "output/haptic"},
         {}, {}},
        // A profile the IntentBody layer does not suggest itself (app-pattern tests).
        {"/interaction_profiles/hp/mixed_reality_controller",
         {"input/menu/click", "input/squeeze/value", "input/trigger/value", "input/thumbstick", "input/thumbstick/x",
          "input/thumbstick/y", "input/thumbstick/click", "input/grip/pose", "input/aim/pose", "output/haptic"},
         {"input/x/click", "input/y/click"}, {"input/a/click", "input/b/click"}},
    };
    return p;
}

const ProfileInfo* find_profile(const std::string& path) {
    for (const auto& p : profiles())
        if (path == p.path) return &p;
    return nullptr;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// Is `binding` a valid input/output path for `profile` (identifier alone or with component)?
bool binding_valid(const ProfileInfo& p, const std::string& binding) {
    for (const char* hand : {"left", "right"}) {
        const std::string prefix = std::string("/user/hand/") + hand + "/";
        if (!starts_with(binding, prefix)) continue;
        const std::string rest = binding.substr(prefix.size());
        auto match = [&](const std::vector<const char*>& v) {
            for (const char* c : v) {
                const std::string comp = c;
                if (comp == rest || starts_with(comp, rest + "/")) return true;
            }
            return false;
        };
        return match(p.both) || match(std::strcmp(hand, "left") == 0 ? p.left_only : p.right_only);
    }
    return false;
}

bool valid_name(const char* s) {
    if (!s[0]) return false;
    for (const char* c = s; *c; ++c)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '-' || *c == '_' || *c == '.')) return false;
    return true;
}

// Bindings of `a` in the session's current profile (optionally only for `hand`).
std::vector<std::string> bound_paths(const Session& s, const Action& a, XrPath hand) {
    std::vector<std::string> out;
    if (s.profile == XR_NULL_PATH) return out;
    auto it = s.instance->suggested.find(s.profile);
    if (it == s.instance->suggested.end()) return out;
    for (const Binding& b : it->second) {
        if (b.action != &a) continue;
        const std::string& p = s.instance->paths[b.path];
        if (hand != XR_NULL_PATH && !starts_with(p, s.instance->paths[hand] + "/")) continue;
        out.push_back(p);
    }
    return out;
}

// A reproducible input value per bound path: a slow wave with a phase from the path's name.
float input_value(const Session& s, const std::string& path, XrTime time, int axis) {
    // Menu and system buttons stay released, as a user would leave them (apps quit on them).
    if (path.find("/input/menu/") != std::string::npos || path.find("/input/system/") != std::string::npos) return 0.0f;
    uint32_t h = 2166136261u;
    for (char c : path) h = (h ^ uint8_t(c)) * 16777619u;
    const double t = double(time - s.first_display_time) * 1e-9;
    return float(0.5 + 0.5 * std::sin(1.7 * t + double(h % 628) / 100.0 + axis));
}

bool is_attached(const Session& s, const ActionSet* set) {
    return std::find(s.attached_sets.begin(), s.attached_sets.end(), set) != s.attached_sets.end();
}

Session* session_of(XrSession h) { return get<Session>(h, Tag::Session); }

// Shared checks of xrGetActionState*: returns the action or sets *out_result.
Action* state_action(const char* fn, Session* s, const XrActionStateGetInfo* info, XrActionType want, XrResult* out_result) {
    *out_result = XR_SUCCESS;
    if (!s) {
        *out_result = reject(fn, XR_ERROR_HANDLE_INVALID, "session");
        return nullptr;
    }
    if (!info || info->type != XR_TYPE_ACTION_STATE_GET_INFO) {
        *out_result = reject(fn, XR_ERROR_VALIDATION_FAILURE, "getInfo null or wrong structure type");
        return nullptr;
    }
    Action* a = get<Action>(info->action, Tag::Action);
    if (!a) {
        *out_result = reject(fn, XR_ERROR_HANDLE_INVALID, "action");
        return nullptr;
    }
    const bool type_ok = want == XR_ACTION_TYPE_BOOLEAN_INPUT   ? a->type == want
                         : want == XR_ACTION_TYPE_FLOAT_INPUT   ? a->type == want
                         : want == XR_ACTION_TYPE_VECTOR2F_INPUT ? a->type == want
                                                                 : a->type == XR_ACTION_TYPE_POSE_INPUT;
    if (!type_ok) {
        *out_result = reject(fn, XR_ERROR_ACTION_TYPE_MISMATCH, "action '" + a->name + "'");
        return nullptr;
    }
    if (!is_attached(*s, a->set)) {
        *out_result = reject(fn, XR_ERROR_ACTIONSET_NOT_ATTACHED, "action set of '" + a->name + "'");
        return nullptr;
    }
    if (info->subactionPath != XR_NULL_PATH &&
        std::find(a->subactions.begin(), a->subactions.end(), info->subactionPath) == a->subactions.end()) {
        *out_result = reject(fn, XR_ERROR_PATH_UNSUPPORTED, "subactionPath not declared for '" + a->name + "'");
        return nullptr;
    }
    return a;
}

}  // namespace

void destroy_action_set_objects(ActionSet* set) {
    for (Action* a : set->actions) {
        unregister_object(a);
        delete a;
    }
    unregister_object(set);
    delete set;
}

XrResult XRAPI_CALL mock_xrCreateActionSet(XrInstance instance, const XrActionSetCreateInfo* info, XrActionSet* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!info || !out || info->type != XR_TYPE_ACTION_SET_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (!valid_name(info->actionSetName)) return reject(__func__, XR_ERROR_PATH_FORMAT_INVALID, "actionSetName");
    if (!info->localizedActionSetName[0]) return reject(__func__, XR_ERROR_LOCALIZED_NAME_INVALID, "localizedActionSetName");
    for (ActionSet* s : inst->action_sets)
        if (s->name == info->actionSetName) return reject(__func__, XR_ERROR_NAME_DUPLICATED, info->actionSetName);
    auto* set = new ActionSet;
    set->instance = inst;
    set->name = info->actionSetName;
    set->priority = info->priority;
    register_object(set);
    inst->action_sets.push_back(set);
    *out = reinterpret_cast<XrActionSet>(set);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroyActionSet(XrActionSet handle) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    ActionSet* set = get<ActionSet>(handle, Tag::ActionSet);
    if (!set) return reject(__func__, XR_ERROR_HANDLE_INVALID, "actionSet");
    auto& v = set->instance->action_sets;
    v.erase(std::remove(v.begin(), v.end(), set), v.end());
    destroy_action_set_objects(set);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrCreateAction(XrActionSet handle, const XrActionCreateInfo* info, XrAction* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    ActionSet* set = get<ActionSet>(handle, Tag::ActionSet);
    if (!set) return reject(__func__, XR_ERROR_HANDLE_INVALID, "actionSet");
    if (!info || !out || info->type != XR_TYPE_ACTION_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (set->attached) return reject(__func__, XR_ERROR_ACTIONSETS_ALREADY_ATTACHED, "set is attached");
    if (!valid_name(info->actionName)) return reject(__func__, XR_ERROR_PATH_FORMAT_INVALID, "actionName");
    if (!info->localizedActionName[0]) return reject(__func__, XR_ERROR_LOCALIZED_NAME_INVALID, "localizedActionName");
    switch (info->actionType) {
        case XR_ACTION_TYPE_BOOLEAN_INPUT: case XR_ACTION_TYPE_FLOAT_INPUT: case XR_ACTION_TYPE_VECTOR2F_INPUT:
        case XR_ACTION_TYPE_POSE_INPUT: case XR_ACTION_TYPE_VIBRATION_OUTPUT: break;
        default: return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "actionType");
    }
    for (Action* a : set->actions)
        if (a->name == info->actionName) return reject(__func__, XR_ERROR_NAME_DUPLICATED, info->actionName);
    auto* a = new Action;
    a->set = set;
    a->name = info->actionName;
    a->type = info->actionType;
    for (uint32_t i = 0; i < info->countSubactionPaths; ++i) {
        const std::string* p = path_string(*set->instance, info->subactionPaths[i]);
        if (!p) {
            delete a;
            return reject(__func__, XR_ERROR_PATH_INVALID, "subaction path");
        }
        if (*p != "/user/hand/left" && *p != "/user/hand/right" && *p != "/user/head" && *p != "/user/gamepad") {
            delete a;
            return reject(__func__, XR_ERROR_PATH_UNSUPPORTED, "subaction path " + *p);
        }
        a->subactions.push_back(info->subactionPaths[i]);
    }
    register_object(a);
    set->actions.push_back(a);
    *out = reinterpret_cast<XrAction>(a);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrDestroyAction(XrAction handle) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Action* a = get<Action>(handle, Tag::Action);
    if (!a) return reject(__func__, XR_ERROR_HANDLE_INVALID, "action");
    auto& v = a->set->actions;
    v.erase(std::remove(v.begin(), v.end(), a), v.end());
    unregister_object(a);
    delete a;
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrSuggestInteractionProfileBindings(XrInstance instance,
                                                            const XrInteractionProfileSuggestedBinding* sb) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Instance* inst = get<Instance>(instance, Tag::Instance);
    if (!inst) return reject(__func__, XR_ERROR_HANDLE_INVALID, "instance");
    if (!sb || sb->type != XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (sb->countSuggestedBindings == 0 || !sb->suggestedBindings)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "no bindings");
    if (inst->any_attached) return reject(__func__, XR_ERROR_ACTIONSETS_ALREADY_ATTACHED, "a session has attached action sets");
    const std::string* profile = path_string(*inst, sb->interactionProfile);
    if (!profile) return reject(__func__, XR_ERROR_PATH_INVALID, "interactionProfile");
    const ProfileInfo* info = find_profile(*profile);
    if (!info) return reject(__func__, XR_ERROR_PATH_UNSUPPORTED, "interaction profile " + *profile);
    std::vector<Binding> bindings;
    for (uint32_t i = 0; i < sb->countSuggestedBindings; ++i) {
        const XrActionSuggestedBinding& b = sb->suggestedBindings[i];
        Action* a = get<Action>(b.action, Tag::Action);
        if (!a) return reject(__func__, XR_ERROR_HANDLE_INVALID, "suggestedBindings[" + std::to_string(i) + "].action");
        const std::string* p = path_string(*inst, b.binding);
        if (!p) return reject(__func__, XR_ERROR_PATH_INVALID, "suggestedBindings[" + std::to_string(i) + "].binding");
        if (!binding_valid(*info, *p)) return reject(__func__, XR_ERROR_PATH_UNSUPPORTED, *p + " for " + *profile);
        bindings.push_back({a, b.binding});
    }
    if (!inst->suggested.count(sb->interactionProfile)) inst->suggestion_order.push_back(sb->interactionProfile);
    inst->suggested[sb->interactionProfile] = std::move(bindings);  // a later call replaces the earlier one
    return XR_SUCCESS;
}

void choose_interaction_profile(Session& s) {
    Instance& inst = *s.instance;
    const XrPath native = intern_path(inst, inst.config.interaction_profile);
    if (inst.suggested.count(native)) s.profile = native;
    else if (!inst.suggestion_order.empty()) s.profile = inst.suggestion_order.front();
    else s.profile = XR_NULL_PATH;
    if (s.profile != XR_NULL_PATH) {
        XrEventDataInteractionProfileChanged e{XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED};
        e.session = reinterpret_cast<XrSession>(&s);
        push_event_raw(inst, &e, sizeof e);
    }
}

XrResult XRAPI_CALL mock_xrAttachSessionActionSets(XrSession session, const XrSessionActionSetsAttachInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (info->countActionSets == 0 || !info->actionSets) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "no action sets");
    if (!s->attached_sets.empty()) return reject(__func__, XR_ERROR_ACTIONSETS_ALREADY_ATTACHED, "session already attached");
    std::vector<ActionSet*> sets;
    for (uint32_t i = 0; i < info->countActionSets; ++i) {
        ActionSet* set = get<ActionSet>(info->actionSets[i], Tag::ActionSet);
        if (!set) return reject(__func__, XR_ERROR_HANDLE_INVALID, "actionSets[" + std::to_string(i) + "]");
        sets.push_back(set);
    }
    for (ActionSet* set : sets) set->attached = true;
    s->attached_sets = sets;
    s->instance->any_attached = true;
    choose_interaction_profile(*s);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetCurrentInteractionProfile(XrSession session, XrPath top, XrInteractionProfileState* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!out || out->type != XR_TYPE_INTERACTION_PROFILE_STATE)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    if (s->attached_sets.empty()) return reject(__func__, XR_ERROR_ACTIONSET_NOT_ATTACHED, "no action sets attached");
    const std::string* p = path_string(*s->instance, top);
    if (!p) return reject(__func__, XR_ERROR_PATH_INVALID, "topLevelUserPath");
    if (*p == "/user/hand/left" || *p == "/user/hand/right") out->interactionProfile = s->profile;
    else if (*p == "/user/head" || *p == "/user/gamepad") out->interactionProfile = XR_NULL_PATH;
    else return reject(__func__, XR_ERROR_PATH_UNSUPPORTED, *p);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrSyncActions(XrSession session, const XrActionsSyncInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_ACTIONS_SYNC_INFO) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "syncInfo");
    if (info->countActiveActionSets && !info->activeActionSets)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "activeActionSets is null");
    std::vector<std::pair<ActionSet*, XrPath>> active;
    for (uint32_t i = 0; i < info->countActiveActionSets; ++i) {
        ActionSet* set = get<ActionSet>(info->activeActionSets[i].actionSet, Tag::ActionSet);
        if (!set) return reject(__func__, XR_ERROR_HANDLE_INVALID, "activeActionSets[" + std::to_string(i) + "]");
        if (!is_attached(*s, set)) return reject(__func__, XR_ERROR_ACTIONSET_NOT_ATTACHED, "set '" + set->name + "'");
        active.push_back({set, info->activeActionSets[i].subactionPath});
    }
    if (fault_active(*s->instance, FaultKind::kSyncFails)) return XR_ERROR_RUNTIME_FAILURE;  // states stay as they were
    const bool focused = s->state == XR_SESSION_STATE_FOCUSED;
    const XrTime now = s->last_predicted ? s->last_predicted : now_ns();
    for (ActionSet* set : s->attached_sets) {
        for (Action* a : set->actions) {
            std::vector<XrPath> subs = a->subactions;
            subs.push_back(XR_NULL_PATH);
            for (XrPath sub : subs) {
                bool set_active = false;
                for (auto& [aset, asub] : active)
                    if (aset == set && (asub == XR_NULL_PATH || asub == sub)) set_active = true;
                ActionValue& v = s->values[{a, sub}];
                const auto paths = bound_paths(*s, *a, sub);
                const bool act = focused && set_active && !paths.empty();
                float value = 0, x = 0, y = 0;
                for (const auto& p : paths) {
                    value = std::max(value, input_value(*s, p, now, 0));
                    x = std::max(x, 2 * input_value(*s, p, now, 1) - 1);
                    y = std::max(y, 2 * input_value(*s, p, now, 2) - 1);
                }
                if (a->type == XR_ACTION_TYPE_BOOLEAN_INPUT) value = value > 0.5f ? 1.0f : 0.0f;
                if (!act) value = x = y = 0;
                v.changed = act && v.active == act && (value != v.value || x != v.x || y != v.y);
                if (v.changed || act != v.active) v.last_change = now;
                v.active = act;
                v.value = value;
                v.x = x;
                v.y = y;
            }
        }
    }
    return focused ? XR_SUCCESS : XR_SESSION_NOT_FOCUSED;
}

namespace {

// The shared body of xrGetActionState*: checks, then `fill(value)` writes the type's state.
// Every state type carries the same changedSinceLastSync / lastChangeTime / isActive fields.
template <typename State, typename Fill>
XrResult get_action_state(const char* fn, XrSession session, const XrActionStateGetInfo* info, XrActionType type,
                          XrStructureType out_type, State* out, Fill fill) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    XrResult r;
    Action* a = state_action(fn, s, info, type, &r);
    if (!a) return r;
    if (!out || out->type != out_type) return reject(fn, XR_ERROR_VALIDATION_FAILURE, "state");
    const ActionValue& v = s->values[{a, info->subactionPath}];
    fill(v);
    out->changedSinceLastSync = v.changed;
    out->lastChangeTime = v.last_change;
    out->isActive = v.active;
    return XR_SUCCESS;
}

}  // namespace

XrResult XRAPI_CALL mock_xrGetActionStateBoolean(XrSession session, const XrActionStateGetInfo* info, XrActionStateBoolean* out) {
    return get_action_state(__func__, session, info, XR_ACTION_TYPE_BOOLEAN_INPUT, XR_TYPE_ACTION_STATE_BOOLEAN, out,
                            [&](const ActionValue& v) { out->currentState = v.value > 0.5f; });
}

XrResult XRAPI_CALL mock_xrGetActionStateFloat(XrSession session, const XrActionStateGetInfo* info, XrActionStateFloat* out) {
    return get_action_state(__func__, session, info, XR_ACTION_TYPE_FLOAT_INPUT, XR_TYPE_ACTION_STATE_FLOAT, out,
                            [&](const ActionValue& v) { out->currentState = v.value; });
}

XrResult XRAPI_CALL mock_xrGetActionStateVector2f(XrSession session, const XrActionStateGetInfo* info, XrActionStateVector2f* out) {
    return get_action_state(__func__, session, info, XR_ACTION_TYPE_VECTOR2F_INPUT, XR_TYPE_ACTION_STATE_VECTOR2F, out,
                            [&](const ActionValue& v) { out->currentState = {v.x, v.y}; });
}

XrResult XRAPI_CALL mock_xrGetActionStatePose(XrSession session, const XrActionStateGetInfo* info, XrActionStatePose* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    XrResult r;
    Action* a = state_action(__func__, s, info, XR_ACTION_TYPE_POSE_INPUT, &r);
    if (!a) return r;
    if (!out || out->type != XR_TYPE_ACTION_STATE_POSE) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "state");
    out->isActive = s->values[{a, info->subactionPath}].active;
    return XR_SUCCESS;
}

bool action_pose_in_world(const Session& s, const Action& a, XrPath subaction, XrTime time, XrPosef* out) {
    if (!is_attached(s, a.set)) return false;
    const auto paths = bound_paths(s, a, subaction);
    for (const std::string& p : paths) {
        const bool left = starts_with(p, "/user/hand/left/");
        const bool grip = p.find("/input/grip") != std::string::npos;
        const bool aim = p.find("/input/aim") != std::string::npos;
        if (!grip && !aim) continue;
        const auto smp = world_sample(s, time);
        if (!(smp.flags & (left ? intentbody::kLeftValid : intentbody::kRightValid))) return false;
        Eigen::Isometry3d pose = to_iso(left ? smp.left : smp.right);
        if (aim) {  // aim: 5 cm ahead of the grip, tilted down 30 degrees
            Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
            off.translation() = Eigen::Vector3d(0, 0, -0.05);
            off.linear() = Eigen::AngleAxisd(-0.5236, Eigen::Vector3d::UnitX()).toRotationMatrix();
            pose = pose * off;
        }
        *out = to_pose(pose);
        return true;
    }
    return false;
}

XrResult XRAPI_CALL mock_xrCreateActionSpace(XrSession session, const XrActionSpaceCreateInfo* info, XrSpace* out) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || !out || info->type != XR_TYPE_ACTION_SPACE_CREATE_INFO)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    Action* a = get<Action>(info->action, Tag::Action);
    if (!a) return reject(__func__, XR_ERROR_HANDLE_INVALID, "action");
    if (a->type != XR_ACTION_TYPE_POSE_INPUT) return reject(__func__, XR_ERROR_ACTION_TYPE_MISMATCH, "not a pose action");
    if (info->subactionPath != XR_NULL_PATH &&
        std::find(a->subactions.begin(), a->subactions.end(), info->subactionPath) == a->subactions.end())
        return reject(__func__, XR_ERROR_PATH_UNSUPPORTED, "subactionPath not declared");
    if (!pose_finite_unit(info->poseInActionSpace)) return reject(__func__, XR_ERROR_POSE_INVALID, "poseInActionSpace");
    auto* sp = new Space;
    sp->session = s;
    sp->kind = SpaceKind::Action;
    sp->action = a;
    sp->subaction = info->subactionPath;
    sp->offset = info->poseInActionSpace;
    register_object(sp);
    s->spaces.insert(sp);
    *out = reinterpret_cast<XrSpace>(sp);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrEnumerateBoundSourcesForAction(XrSession session, const XrBoundSourcesForActionEnumerateInfo* info,
                                                         uint32_t capacity, uint32_t* count, XrPath* sources) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_BOUND_SOURCES_FOR_ACTION_ENUMERATE_INFO || !count)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    Action* a = get<Action>(info->action, Tag::Action);
    if (!a) return reject(__func__, XR_ERROR_HANDLE_INVALID, "action");
    if (!is_attached(*s, a->set)) return reject(__func__, XR_ERROR_ACTIONSET_NOT_ATTACHED, "action set");
    const auto paths = bound_paths(*s, *a, XR_NULL_PATH);
    *count = static_cast<uint32_t>(paths.size());
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < paths.size()) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    for (size_t i = 0; i < paths.size(); ++i) sources[i] = intern_path(*s->instance, paths[i]);
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrGetInputSourceLocalizedName(XrSession session, const XrInputSourceLocalizedNameGetInfo* info,
                                                      uint32_t capacity, uint32_t* count, char* buffer) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    Session* s = session_of(session);
    if (!s) return reject(__func__, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_INPUT_SOURCE_LOCALIZED_NAME_GET_INFO || !count)
        return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "null or wrong structure type");
    const std::string* p = path_string(*s->instance, info->sourcePath);
    if (!p) return reject(__func__, XR_ERROR_PATH_INVALID, "sourcePath");
    *count = static_cast<uint32_t>(p->size() + 1);
    if (capacity == 0) return XR_SUCCESS;
    if (capacity < *count) return reject(__func__, XR_ERROR_SIZE_INSUFFICIENT, "capacity");
    std::memcpy(buffer, p->c_str(), p->size() + 1);
    return XR_SUCCESS;
}

static XrResult haptic_checks(const char* fn, XrSession session, const XrHapticActionInfo* info) {
    Session* s = session_of(session);
    if (!s) return reject(fn, XR_ERROR_HANDLE_INVALID, "session");
    if (!info || info->type != XR_TYPE_HAPTIC_ACTION_INFO) return reject(fn, XR_ERROR_VALIDATION_FAILURE, "hapticActionInfo");
    Action* a = get<Action>(info->action, Tag::Action);
    if (!a) return reject(fn, XR_ERROR_HANDLE_INVALID, "action");
    if (a->type != XR_ACTION_TYPE_VIBRATION_OUTPUT) return reject(fn, XR_ERROR_ACTION_TYPE_MISMATCH, "not a vibration action");
    if (!is_attached(*s, a->set)) return reject(fn, XR_ERROR_ACTIONSET_NOT_ATTACHED, "action set");
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrApplyHapticFeedback(XrSession session, const XrHapticActionInfo* info, const XrHapticBaseHeader* h) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    const XrResult r = haptic_checks(__func__, session, info);
    if (XR_FAILED(r)) return r;
    if (!h || h->type != XR_TYPE_HAPTIC_VIBRATION) return reject(__func__, XR_ERROR_VALIDATION_FAILURE, "hapticFeedback");
    return XR_SUCCESS;
}

XrResult XRAPI_CALL mock_xrStopHapticFeedback(XrSession session, const XrHapticActionInfo* info) {
    std::lock_guard<std::recursive_mutex> lock(big_lock());
    return haptic_checks(__func__, session, info);
}

}  // namespace mock
