// The only place that knows the operating system: environment, file paths, the path of this
// library, thread names, file locks, the live view's socket. Everything else in the layer stays
// portable C++20. Every string here is UTF-8, on Windows too (converted to and from UTF-16 at the
// system call; files are opened through estimator/file_path.h, the estimator's one OS-aware file).
#pragma once
#include <cstdint>
#include <optional>
#include <string>

// Marks the loader's entry point as exported from the layer library.
#if defined(_WIN32)
#define INTENTBODY_EXPORT __declspec(dllexport)
#else
#define INTENTBODY_EXPORT __attribute__((visibility("default")))
#endif

namespace intentbody::layer::platform {

// The variable's value, or nullopt when unset. Empty values count as set (Windows has none: there
// setting a variable to "" removes it).
std::optional<std::string> get_env(const char* name);
// Folder part of `path` ("" -> "."), without the trailing separator.
std::string directory_of(const std::string& path);
// `path` unchanged when absolute, else joined to `base_dir`.
std::string resolve_path(const std::string& base_dir, const std::string& path);
bool file_exists(const std::string& path);
// What changes when a file is replaced or rewritten (its modification time and size); nullopt when
// it is not a readable regular file. For watching a file by polling.
struct FileStamp {
    long long mtime = 0;  // the file clock's ticks
    unsigned long long size = 0;
    bool operator==(const FileStamp&) const = default;
};
std::optional<FileStamp> file_stamp(const std::string& path);
// Absolute path of the shared library this code is linked into ("" if unknown). Windows: the DLL's
// full name, however long (GetModuleFileNameW).
std::string this_library_path();
// Names the calling thread (shown by top/gdb; on Windows by debuggers and ETW, through
// SetThreadDescription, looked up at run time: Windows 10 1607 and later, and Wine, have it;
// where it is missing the thread stays unnamed). At most 15 characters are kept on Linux.
void set_current_thread_name(const char* name);
long process_id();

// A UDP socket that sends to 127.0.0.1 only, never blocking (the live view, layer/live_view.h).
// udp_open returns -1 when no socket can be made; udp_send returns false when the datagram was not
// sent (nobody listening is not an error it reports: the datagram is simply dropped).
int udp_open();
bool udp_send_loopback(int socket, unsigned short port, const void* data, size_t size);
void udp_close(int socket);

// An exclusive lock on a file (created if missing), held until unlock_file: what keeps two
// recorders, in one process or two, from writing one file. Linux: flock. Windows: LockFileEx on one
// byte far past any data (offset 2^63 - 2^32), so it stops a second lock but no reader or writer of
// the data, Windows' locks being mandatory for the bytes they cover. -1 is no handle.
enum class FileLock { kLocked, kHeldByOther, kCannotOpen };
FileLock lock_file(const std::string& path, std::intptr_t* handle);
void unlock_file(std::intptr_t handle);
// True when the locked file has been deleted while it is held (Linux: its last name removed;
// Windows: a delete pending on it; the recorder's own writer does not share delete access, so
// Windows refuses the deletion of a file being recorded in the first place).
bool locked_file_deleted(std::intptr_t handle);

}  // namespace intentbody::layer::platform
