// The only place that knows the operating system: environment, file paths, the path of this
// library, thread names. Everything else in the layer stays portable C++20.
#pragma once
#include <optional>
#include <string>

// Marks the loader's entry point as exported from the layer library.
#if defined(_WIN32)
#define INTENTBODY_EXPORT __declspec(dllexport)
#else
#define INTENTBODY_EXPORT __attribute__((visibility("default")))
#endif

namespace intentbody::layer::platform {

// The variable's value, or nullopt when unset. Empty values count as set.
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
// Absolute path of the shared library this code is linked into ("" if unknown).
std::string this_library_path();
// Names the calling thread (shown by top/gdb); at most 15 characters are kept on Linux.
void set_current_thread_name(const char* name);
long process_id();

// A UDP socket that sends to 127.0.0.1 only, never blocking (the live view, layer/live_view.h).
// udp_open returns -1 when no socket can be made; udp_send returns false when the datagram was not
// sent (nobody listening is not an error it reports: the datagram is simply dropped).
int udp_open();
bool udp_send_loopback(int socket, unsigned short port, const void* data, size_t size);
void udp_close(int socket);

// An exclusive advisory lock on a file (created if missing), held until unlock_file: what keeps
// two recorders from writing one file. Where the OS offers no such lock (Windows, for now) every
// lock succeeds without locking anything.
enum class FileLock { kLocked, kHeldByOther, kCannotOpen };
FileLock lock_file(const std::string& path, int* handle);
void unlock_file(int handle);
// True when the locked file's last name has been removed while it is held (deleted under us).
bool locked_file_deleted(int handle);

}  // namespace intentbody::layer::platform
