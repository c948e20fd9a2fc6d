// The layer's own action set (a grip pose per hand), merged into the app's input calls
// (actions.cpp), and attached / synced alone for apps that do not do it themselves.
#pragma once

namespace intentbody::layer {

struct InstanceState;
struct SessionState;

// Creates the layer's action set and grip action once per instance. False on failure (logged).
bool ensure_layer_actions(InstanceState& inst);

// Attaches only the layer's action set (the app never attached any). Tried once per session.
void attach_layer_set_alone(SessionState& s);
// Syncs only the layer's action set (the app is not calling xrSyncActions).
void sync_layer_set_alone(SessionState& s);

}  // namespace intentbody::layer
