#include "layer/platform.h"

#include <cstdlib>
#include <filesystem>

#if defined(_WIN32)
#include <winsock2.h>
#include <windows.h>
#include <process.h>
#else
#include <dlfcn.h>
#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#endif

namespace intentbody::layer::platform {

std::optional<std::string> get_env(const char* name) {
    const char* v = std::getenv(name);
    if (!v) return std::nullopt;
    return std::string(v);
}

std::string directory_of(const std::string& path) {
    const std::filesystem::path p(path);
    const auto parent = p.parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
    if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
    return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

bool file_exists(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::optional<FileStamp> file_stamp(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    const auto mtime = std::filesystem::last_write_time(path, ec);
    if (ec) return std::nullopt;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) return std::nullopt;
    return FileStamp{static_cast<long long>(mtime.time_since_epoch().count()), static_cast<unsigned long long>(size)};
}

std::string this_library_path() {
#if defined(_WIN32)
    HMODULE module = nullptr;
    if (!GetModuleHandleExA(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            reinterpret_cast<LPCSTR>(&this_library_path), &module))
        return {};
    char buf[MAX_PATH];
    const DWORD n = GetModuleFileNameA(module, buf, MAX_PATH);
    return n ? std::string(buf, n) : std::string();
#else
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&this_library_path), &info) == 0 || !info.dli_fname) return {};
    std::error_code ec;
    const auto abs = std::filesystem::absolute(info.dli_fname, ec);
    return ec ? std::string(info.dli_fname) : abs.string();
#endif
}

void set_current_thread_name(const char* name) {
#if defined(__linux__)
    char buf[16] = {};
    for (int i = 0; i < 15 && name[i]; ++i) buf[i] = name[i];
    pthread_setname_np(pthread_self(), buf);
#else
    (void)name;
#endif
}

long process_id() {
#if defined(_WIN32)
    return static_cast<long>(_getpid());
#else
    return static_cast<long>(::getpid());
#endif
}

#if defined(_WIN32)
int udp_open() {
    static const bool started = [] {
        WSADATA d;
        return WSAStartup(MAKEWORD(2, 2), &d) == 0;
    }();
    if (!started) return -1;
    const SOCKET s = ::socket(AF_INET, SOCK_DGRAM, IPPROTO_UDP);
    if (s == INVALID_SOCKET) return -1;
    u_long nonblocking = 1;
    ioctlsocket(s, FIONBIO, &nonblocking);
    return static_cast<int>(s);
}

bool udp_send_loopback(int socket, unsigned short port, const void* data, size_t size) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::sendto(static_cast<SOCKET>(socket), static_cast<const char*>(data), static_cast<int>(size), 0,
                    reinterpret_cast<const sockaddr*>(&to), sizeof to) == static_cast<int>(size);
}

void udp_close(int socket) {
    if (socket >= 0) ::closesocket(static_cast<SOCKET>(socket));
}
#else
int udp_open() {
    const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (s < 0) return -1;
    ::fcntl(s, F_SETFL, ::fcntl(s, F_GETFL) | O_NONBLOCK);
    return s;
}

bool udp_send_loopback(int socket, unsigned short port, const void* data, size_t size) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::sendto(socket, data, size, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
           static_cast<ssize_t>(size);
}

void udp_close(int socket) {
    if (socket >= 0) ::close(socket);
}
#endif

FileLock lock_file(const std::string& path, int* handle) {
    *handle = -1;
#if defined(_WIN32)
    (void)path;
    return FileLock::kLocked;
#else
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return FileLock::kCannotOpen;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        return FileLock::kHeldByOther;
    }
    *handle = fd;
    return FileLock::kLocked;
#endif
}

void unlock_file(int handle) {
#if !defined(_WIN32)
    if (handle >= 0) ::close(handle);  // closing drops the lock
#else
    (void)handle;
#endif
}

bool locked_file_deleted(int handle) {
#if defined(_WIN32)
    (void)handle;
    return false;
#else
    struct stat st {};
    return handle >= 0 && ::fstat(handle, &st) == 0 && st.st_nlink == 0;
#endif
}

}  // namespace intentbody::layer::platform
