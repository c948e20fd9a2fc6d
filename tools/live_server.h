// `intentbody view --live`: receives the layer's live bodies (layer/live_view.h, UDP on
// 127.0.0.1) and serves the 3D page and a Server-Sent Events stream of those bodies on
// 127.0.0.1 (HTTP). A minimal server of its own, POSIX sockets and poll(): the one small HTTP
// library Debian 12 has (cpp-httplib 0.11) is built with OpenSSL, zlib and Brotli, whose
// development packages its header then needs, for one loopback page and one event stream.
#pragma once
#include <functional>
#include <string>

#include "layer/live_view.h"

namespace intentbody::view {

// What a caller of serve_live adds (`calibrate --guide`): each body received, and an event of its
// own sent to every page (a JSON object; "" for none), asked for every 0.2 s at most.
struct LiveHooks {
    std::function<void(const layer::LivePacket&)> on_body;
    std::function<std::string()> extra_event;
};

// Ctrl-C ends a serve_live of these commands: after interrupt_on_ctrl_c(), interrupted() is true
// once SIGINT has come (the process is not killed, so a recording in progress is closed).
void interrupt_on_ctrl_c();
bool interrupted();

// Serves `page` at / and the bodies at /events until stop() is true (checked every 0.2 s).
// ready(url) is called once both sockets are bound. Throws std::runtime_error naming the port
// when one cannot be bound.
void serve_live(unsigned short udp_port, unsigned short http_port, const std::string& page,
                const std::function<void(const std::string&)>& ready, const std::function<bool()>& stop,
                const LiveHooks& hooks = {});

}  // namespace intentbody::view
