#include "layer/platform.h"

#include <cstdlib>
#include <filesystem>

#include "estimator/file_path.h"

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

#if defined(_WIN32)
namespace {

std::wstring wide(const std::string& utf8) {
    if (utf8.empty()) return {};
    const int n = MultiByteToWideChar(CP_UTF8, 0, utf8.data(), int(utf8.size()), nullptr, 0);
    std::wstring out(size_t(n > 0 ? n : 0), L'\0');
    if (n > 0) MultiByteToWideChar(CP_UTF8, 0, utf8.data(), int(utf8.size()), out.data(), n);
    return out;
}

std::string narrow(const wchar_t* s, size_t len) {
    if (len == 0) return {};
    const int n = WideCharToMultiByte(CP_UTF8, 0, s, int(len), nullptr, 0, nullptr, nullptr);
    std::string out(size_t(n > 0 ? n : 0), '\0');
    if (n > 0) WideCharToMultiByte(CP_UTF8, 0, s, int(len), out.data(), n, nullptr, nullptr);
    return out;
}

}  // namespace
#endif

std::optional<std::string> get_env(const char* name) {
#if defined(_WIN32)
    // The process's environment block, as UTF-16 (getenv would give the ANSI code page, and only
    // the C runtime's copy of the environment).
    const std::wstring wname = wide(name);
    std::wstring value(256, L'\0');
    for (;;) {
        SetLastError(ERROR_SUCCESS);
        const DWORD n = GetEnvironmentVariableW(wname.c_str(), value.data(), DWORD(value.size()));
        if (n == 0) {
            if (GetLastError() == ERROR_ENVVAR_NOT_FOUND) return std::nullopt;
            return std::string();
        }
        if (n < value.size()) return narrow(value.data(), n);
        value.resize(n);  // n counts the terminating null when the buffer was too small
    }
#else
    const char* v = std::getenv(name);
    if (!v) return std::nullopt;
    return std::string(v);
#endif
}

std::string directory_of(const std::string& path) {
    const auto parent = path_from_utf8(path).parent_path();
    return parent.empty() ? std::string(".") : path_to_utf8(parent);
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
    if (path.empty() || path_from_utf8(path).is_absolute()) return path;
    return path_to_utf8((path_from_utf8(base_dir) / path_from_utf8(path)).lexically_normal());
}

bool file_exists(const std::string& path) {
    std::error_code ec;
    return std::filesystem::is_regular_file(path_from_utf8(path), ec);
}

std::optional<FileStamp> file_stamp(const std::string& utf8_path) {
    std::error_code ec;
    const std::filesystem::path path = path_from_utf8(utf8_path);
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
    if (!GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                            reinterpret_cast<LPCWSTR>(&this_library_path), &module))
        return {};
    std::wstring buf(MAX_PATH, L'\0');
    for (;;) {  // GetModuleFileNameW truncates (and returns the buffer's size) when it is too small
        const DWORD n = GetModuleFileNameW(module, buf.data(), DWORD(buf.size()));
        if (n == 0) return {};
        if (n < buf.size()) return narrow(buf.data(), n);
        if (buf.size() >= 32768) return {};
        buf.resize(buf.size() * 2);
    }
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
#elif defined(_WIN32)
    // Looked up at run time: a DLL importing it would not load on a Windows without it.
    using SetThreadDescriptionFn = HRESULT(WINAPI*)(HANDLE, PCWSTR);
    static const auto set_description = reinterpret_cast<SetThreadDescriptionFn>(
        reinterpret_cast<void*>(GetProcAddress(GetModuleHandleW(L"kernel32.dll"), "SetThreadDescription")));
    if (set_description) set_description(GetCurrentThread(), wide(name).c_str());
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

#if defined(_WIN32)
namespace {
// The locked byte: past any data a recording could have (see platform.h).
constexpr DWORD kLockOffsetLow = 0, kLockOffsetHigh = 0x7fffffff;
}  // namespace

FileLock lock_file(const std::string& path, std::intptr_t* handle) {
    *handle = -1;
    // Every kind of sharing, so the recorder's own writer (and any reader) opens the file beside it.
    const HANDLE h = CreateFileW(path_from_utf8(path).c_str(), GENERIC_READ,
                                 FILE_SHARE_READ | FILE_SHARE_WRITE | FILE_SHARE_DELETE, nullptr, OPEN_ALWAYS,
                                 FILE_ATTRIBUTE_NORMAL, nullptr);
    if (h == INVALID_HANDLE_VALUE) return FileLock::kCannotOpen;
    OVERLAPPED at{};
    at.Offset = kLockOffsetLow;
    at.OffsetHigh = kLockOffsetHigh;
    if (!LockFileEx(h, LOCKFILE_EXCLUSIVE_LOCK | LOCKFILE_FAIL_IMMEDIATELY, 0, 1, 0, &at)) {
        const DWORD err = GetLastError();
        CloseHandle(h);
        return err == ERROR_LOCK_VIOLATION || err == ERROR_IO_PENDING ? FileLock::kHeldByOther : FileLock::kCannotOpen;
    }
    *handle = reinterpret_cast<std::intptr_t>(h);
    return FileLock::kLocked;
}

void unlock_file(std::intptr_t handle) {
    if (handle == -1) return;
    const HANDLE h = reinterpret_cast<HANDLE>(handle);
    OVERLAPPED at{};
    at.Offset = kLockOffsetLow;
    at.OffsetHigh = kLockOffsetHigh;
    UnlockFileEx(h, 0, 1, 0, &at);
    CloseHandle(h);  // would drop the lock by itself, but only once the system gets to it
}

bool locked_file_deleted(std::intptr_t handle) {
    if (handle == -1) return false;
    // A delete pending (Windows keeps the name until the last handle closes), or no name left
    // (deleted with POSIX semantics; Wine, which reports no delete pending, removes the name).
    const HANDLE h = reinterpret_cast<HANDLE>(handle);
    FILE_STANDARD_INFO info{};
    if (GetFileInformationByHandleEx(h, FileStandardInfo, &info, sizeof info) && (info.DeletePending || info.NumberOfLinks == 0))
        return true;
    BY_HANDLE_FILE_INFORMATION by{};
    return GetFileInformationByHandle(h, &by) && by.nNumberOfLinks == 0;
}
#else
FileLock lock_file(const std::string& path, std::intptr_t* handle) {
    *handle = -1;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return FileLock::kCannotOpen;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(fd);
        return FileLock::kHeldByOther;
    }
    *handle = fd;
    return FileLock::kLocked;
}

void unlock_file(std::intptr_t handle) {
    if (handle >= 0) ::close(int(handle));  // closing drops the lock
}

bool locked_file_deleted(std::intptr_t handle) {
    struct stat st {};
    return handle >= 0 && ::fstat(int(handle), &st) == 0 && st.st_nlink == 0;
}
#endif

}  // namespace intentbody::layer::platform
