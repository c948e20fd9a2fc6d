// `intentbody view --live`: receives the layer's live bodies (layer/live_view.h, UDP on
// 127.0.0.1) and serves the 3D page and a Server-Sent Events stream of those bodies on
// 127.0.0.1 (HTTP). A minimal server of its own, POSIX sockets and poll(): the one small HTTP
// library Debian 12 has (cpp-httplib 0.11) is built with OpenSSL, zlib and Brotli, whose
// development packages its header then needs, for one loopback page and one event stream.
#pragma once
#include <functional>
#include <string>

namespace intentbody::view {

// Serves `page` at / and the bodies at /events until stop() is true (checked every 0.2 s).
// ready(url) is called once both sockets are bound. Throws std::runtime_error naming the port
// when one cannot be bound.
void serve_live(unsigned short udp_port, unsigned short http_port, const std::string& page,
                const std::function<void(const std::string&)>& ready, const std::function<bool()>& stop);

}  // namespace intentbody::view
