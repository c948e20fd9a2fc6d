#include "live_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace intentbody::view {

namespace {

std::atomic<bool> g_interrupted{false};

int bound_socket(int type, unsigned short port) {
    const int s = ::socket(AF_INET, type | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (s < 0) throw std::runtime_error(std::string("live view: cannot make a socket: ") + std::strerror(errno));
    const int yes = 1;
    ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // the loopback interface only
    if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        const std::string why = std::strerror(errno);
        ::close(s);
        throw std::runtime_error("live view: 127.0.0.1:" + std::to_string(port) + " (" +
                                 (type == SOCK_DGRAM ? "UDP, the layer's bodies" : "TCP, the page") + "): " + why +
                                 "; another `intentbody view --live`? pick other ports");
    }
    if (type == SOCK_STREAM) ::listen(s, 16);
    return s;
}

// Writes all of `text` to a non-blocking socket, waiting at most ~1 s; false when the peer is gone
// or too slow (it is then dropped: a viewer that cannot keep up must not hold the others).
bool send_all(int fd, const std::string& text) {
    size_t done = 0;
    for (int tries = 0; done < text.size() && tries < 100; ++tries) {
        const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
        if (n > 0) {
            done += size_t(n);
            continue;
        }
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return false;
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, 10);
    }
    return done == text.size();
}

std::string event_of(const layer::LivePacket& k) {
    nlohmann::json j;
    j["stream"] = std::to_string(k.pid) + " " + std::string(k.app, strnlen(k.app, sizeof k.app));
    j["seq"] = k.seq;
    j["t"] = k.t;
    j["sent"] = k.sent_unix_s;
    j["seated"] = k.seated != 0;
    j["flags"] = k.flags;
    auto r4 = [](float v) { return std::round(double(v) * 1e4) / 1e4; };
    nlohmann::json p = nlohmann::json::array(), tr = nlohmann::json::array();
    for (const auto& joint : k.p)
        for (float v : joint) p.push_back(r4(v));
    for (const auto& point : k.tracked)
        for (float v : point) tr.push_back(r4(v));
    j["p"] = std::move(p);
    j["tracked"] = std::move(tr);
    return "data: " + j.dump() + "\n\n";
}

}  // namespace

void interrupt_on_ctrl_c() {
    std::signal(SIGINT, [](int) { g_interrupted = true; });
}
bool interrupted() { return g_interrupted.load(); }

void serve_live(unsigned short udp_port, unsigned short http_port, const std::string& page,
                const std::function<void(const std::string&)>& ready, const std::function<bool()>& stop,
                const LiveHooks& hooks) {
    const int udp = bound_socket(SOCK_DGRAM, udp_port), http = bound_socket(SOCK_STREAM, http_port);
    ready("http://127.0.0.1:" + std::to_string(http_port) + "/");
    struct Client {
        std::string request;
        bool events = false;
    };
    std::map<int, Client> clients;
    auto drop = [&](int fd) {
        ::close(fd);
        clients.erase(fd);
    };
    auto broadcast = [&](const std::string& ev) {
        std::vector<int> gone;
        for (const auto& [fd, c] : clients)
            if (c.events && !send_all(fd, ev)) gone.push_back(fd);
        for (int fd : gone) drop(fd);
    };
    layer::LivePacket packet;
    auto last_extra = std::chrono::steady_clock::now();
    while (!stop()) {
        if (hooks.extra_event && std::chrono::steady_clock::now() - last_extra >= std::chrono::milliseconds(200)) {
            last_extra = std::chrono::steady_clock::now();
            if (const std::string ev = hooks.extra_event(); !ev.empty()) broadcast("data: " + ev + "\n\n");
        }
        std::vector<pollfd> fds = {{udp, POLLIN, 0}, {http, POLLIN, 0}};
        for (const auto& [fd, c] : clients) fds.push_back({fd, short(c.events ? 0 : POLLIN), 0});
        if (::poll(fds.data(), nfds_t(fds.size()), 200) <= 0) continue;
        if (fds[0].revents & POLLIN) {
            for (;;) {  // every datagram waiting; each goes to every event stream
                const ssize_t n = ::recv(udp, &packet, sizeof packet, 0);
                if (n < 0) break;
                if (size_t(n) != sizeof packet || packet.magic != layer::kLiveMagic || packet.version != layer::kLiveVersion) continue;
                if (hooks.on_body) hooks.on_body(packet);
                broadcast(event_of(packet));
            }
        }
        if (fds[1].revents & POLLIN)
            for (int fd; (fd = ::accept4(http, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC)) >= 0;) clients[fd] = Client{};
        for (size_t i = 2; i < fds.size(); ++i) {
            const int fd = fds[i].fd;
            if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            auto it = clients.find(fd);
            if (it == clients.end()) continue;
            char buf[2048];
            const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
            if (n <= 0 || it->second.request.size() > 16384) {
                drop(fd);
                continue;
            }
            it->second.request.append(buf, size_t(n));
            const std::string& req = it->second.request;
            if (req.find("\r\n\r\n") == std::string::npos) continue;
            // "GET /path HTTP/1.1": the page, the event stream, or nothing else.
            const size_t sp = req.find(' '), sp2 = req.find(' ', sp + 1);
            const std::string method = req.substr(0, sp), path = sp == std::string::npos ? "" : req.substr(sp + 1, sp2 - sp - 1);
            if (method == "GET" && path == "/events") {
                it->second.events = true;
                if (!send_all(fd, "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n"
                                  "Connection: keep-alive\r\n\r\n: IntentBody live view\n\n"))
                    drop(fd);
                continue;
            }
            const bool found = method == "GET" && (path == "/" || path.rfind("/#", 0) == 0 || path.rfind("/?", 0) == 0);
            const std::string body = found ? page : "not found\n";
            send_all(fd, std::string(found ? "HTTP/1.1 200 OK" : "HTTP/1.1 404 Not Found") + "\r\nContent-Type: " +
                             (found ? "text/html; charset=utf-8" : "text/plain") + "\r\nContent-Length: " +
                             std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body);
            drop(fd);
        }
    }
    for (const auto& [fd, c] : clients) ::close(fd);
    ::close(udp);
    ::close(http);
}

}  // namespace intentbody::view
