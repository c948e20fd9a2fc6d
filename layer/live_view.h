// The live view (config "live_view", off by default): every body the estimator worker publishes
// also goes out as one UDP datagram to 127.0.0.1:live_view_port, from the worker's thread, never
// the app's; nobody listening costs one dropped datagram. `intentbody view --live` listens and
// shows the bodies of every app that sends, one stream each (pid + app name). Same machine, same
// build: the datagram is this struct's bytes.
#pragma once
#include <cstdint>
#include <type_traits>

#include "estimator/skeleton.h"

namespace intentbody::layer {

inline constexpr uint32_t kLiveMagic = 0x564C4249;  // "IBLV" in the first four bytes
inline constexpr uint16_t kLiveVersion = 2;  // 2: the tracked poses' time and orientations
inline constexpr unsigned short kLiveDefaultPort = 47800;

struct LivePacket {
    uint32_t magic = kLiveMagic;
    uint16_t version = kLiveVersion;
    uint16_t joints = uint16_t(kNumAvatarJoints);
    uint32_t pid = 0;
    uint32_t seq = 0;          // bodies sent by this worker
    double t = 0.0;            // the body's time, runtime clock, seconds
    double sent_unix_s = 0.0;  // wall clock when sent: the viewer's latency readout
    uint8_t seated = 0;        // the mode that made it (auto mode: the one served)
    uint8_t active = 1;
    uint8_t flags = 0;         // TrackingFlags of the input that produced it
    uint8_t reserved = 0;
    char app[36] = {};         // the application's name, NUL-terminated
    float p[kNumAvatarJoints][3] = {};     // joint positions, the session's base space, metres
    float q[kNumAvatarJoints][4] = {};     // joint orientations x, y, z, w
    float tracked[3][3] = {};              // headset, left and right controller positions
    float tracked_q[3][4] = {};            // and their orientations x, y, z, w
    double tracked_t = 0.0;                // their time, runtime clock, seconds (`calibrate --guide` records them)
};
static_assert(std::is_trivially_copyable_v<LivePacket>);

}  // namespace intentbody::layer
