// The layer's own input handling for apps that do not do it themselves (actions.cpp).
#pragma once

namespace intentbody::layer {

struct SessionState;

// Attaches only the layer's action set (the app never attached any). Tried once per session.
void attach_layer_set_alone(SessionState& s);
// Syncs only the layer's action set (the app is not calling xrSyncActions).
void sync_layer_set_alone(SessionState& s);

}  // namespace intentbody::layer
