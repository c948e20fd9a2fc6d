// intentbody-platform-check.exe: the Windows branches of layer/platform.cpp and
// estimator/file_path.cpp, run under Wine by scripts/check-wine (Windows only). Every path it
// uses is under DIR, which the script names with non-ASCII characters; the program is copied
// into DIR too, so its own path (this_library_path of code linked into it) is non-ASCII.
//
//   intentbody-platform-check DIR MODEL.safetensors
// Prints one line per check and closes with "N passed, M failed, K skipped"; exits 1 when any failed.
#include <windows.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "estimator/file_path.h"
#include "estimator/model_file.h"
#include "estimator/recording.h"
#include "estimator/text_util.h"
#include "layer/config.h"
#include "layer/log.h"
#include "layer/platform.h"

namespace {

namespace platform = intentbody::layer::platform;
int g_passed = 0, g_failed = 0, g_skipped = 0;

void check(bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
    (ok ? g_passed : g_failed)++;
}

std::wstring wide(const std::string& s) { return intentbody::path_from_utf8(s).wstring(); }

bool write_text(const std::string& path, const std::string& text) {
    std::FILE* f = intentbody::open_file(path, "wb");
    if (!f) return false;
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    return std::fclose(f) == 0 && ok;
}

std::string read_text(const std::string& path) {
    try {
        return intentbody::read_file(path);
    } catch (const std::exception&) {
        return "<unreadable>";
    }
}

}  // namespace

int wmain(int argc, wchar_t** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: intentbody-platform-check DIR MODEL.safetensors\n");
        return 64;
    }
    const std::string dir = intentbody::path_to_utf8(std::filesystem::path(argv[1]));
    const std::string model_src = intentbody::path_to_utf8(std::filesystem::path(argv[2]));
    bool non_ascii = false;
    for (unsigned char c : dir) non_ascii = non_ascii || c >= 0x80;
    check(non_ascii, "DIR has non-ASCII characters: " + dir);

    // --- UTF-8 names through the file helpers -----------------------------------------------
    const std::string sub = platform::resolve_path(dir, "Модели ü");
    std::error_code ec;
    std::filesystem::create_directories(intentbody::path_from_utf8(sub), ec);
    check(!ec && GetFileAttributesW(wide(sub).c_str()) != INVALID_FILE_ATTRIBUTES,
          "resolve_path + path_from_utf8 make the folder " + sub + " under its Unicode name");
    const std::string model = platform::resolve_path(sub, "modèle 模型.safetensors");
    check(CopyFileW(wide(model_src).c_str(), wide(model).c_str(), FALSE) != 0, "model copied to " + model);
    check(platform::file_exists(model), "file_exists(" + model + ")");
    check(platform::file_stamp(model).has_value() && platform::file_stamp(model)->size > 0, "file_stamp of the model");
    check(platform::directory_of(model) == sub, "directory_of(model) == " + sub + " (is " + platform::directory_of(model) + ")");
    try {
        const intentbody::Model m = intentbody::load_model(model);
        check(m.pose.hidden_size() > 0, "load_model of a non-ASCII path (" + std::to_string(m.pose.hidden_size()) + " hidden units)");
    } catch (const std::exception& e) {
        check(false, std::string("load_model: ") + e.what());
    }

    // --- recording: written and read back under a non-ASCII name --------------------------------
    const std::string rec = platform::resolve_path(dir, "запись é.csv");
    {
        intentbody::RecordingWriter w;
        std::string err;
        check(w.open(rec, {"check=platform"}, &err), "RecordingWriter::open(" + rec + ") " + err);
        intentbody::TrackingSample s;
        s.t = 0.0;
        s.flags = 7;
        s.head.position = {0.f, 1.6f, 0.f};
        check(w.append(s) && w.flush(), "a sample appended");
        w.close();
        try {
            const intentbody::Recording r = intentbody::read_recording(rec);
            check(r.samples.size() == 1 && std::abs(r.samples[0].head.position.y() - 1.6f) < 1e-6f,
                  "read_recording reads it back");
        } catch (const std::exception& e) {
            check(false, std::string("read_recording: ") + e.what());
        }
    }

    // --- the recorder's lock: LockFileEx ---------------------------------------------------------
    std::intptr_t a = -1, b = -1;
    check(platform::lock_file(rec, &a) == platform::FileLock::kLocked && a != -1, "lock_file locks " + rec);
    check(platform::lock_file(rec, &b) == platform::FileLock::kHeldByOther && b == -1,
          "a second lock_file of the same file is refused (kHeldByOther)");
    check(write_text(rec, "#locked\n") && read_text(rec) == "#locked\n",
          "the locked file is still written and read (the lock covers no data)");
    check(!platform::locked_file_deleted(a), "locked_file_deleted is false while the file is there");
    {
        std::FILE* writer = intentbody::open_file(rec, "ab");  // as the recorder's writer holds it
        check(writer && DeleteFileW(wide(rec).c_str()) == 0,
              "a file open by the C runtime's writer cannot be deleted (so the recorder's never is)");
        if (writer) std::fclose(writer);
    }
    check(DeleteFileW(wide(rec).c_str()) != 0, "with only the lock's handle open the file can be deleted");
    {
        // Whether this system reports the delete pending at all (Windows does; Wine 8 does not:
        // its FILE_STANDARD_INFO.DeletePending is always 0): only then can the layer see it.
        FILE_STANDARD_INFO info{};
        const bool reported = GetFileInformationByHandleEx(reinterpret_cast<HANDLE>(a), FileStandardInfo, &info, sizeof info) &&
                              info.DeletePending;
        if (reported) check(platform::locked_file_deleted(a), "locked_file_deleted then reports it (delete pending)");
        else {
            std::printf("skipped: locked_file_deleted after the deletion: this system reports no delete pending (Wine)\n");
            ++g_skipped;
        }
    }
    platform::unlock_file(a);
    check(platform::lock_file(rec, &b) == platform::FileLock::kLocked, "after unlock_file the file locks again");
    platform::unlock_file(b);
    check(platform::lock_file(platform::resolve_path(dir, "no such folder/x.csv"), &b) == platform::FileLock::kCannotOpen,
          "lock_file in a missing folder: kCannotOpen");

    // --- environment: the process's block, UTF-16 -> UTF-8 ---------------------------------------
    SetEnvironmentVariableW(L"INTENTBODY_PLATFORM_CHECK", wide("Grüße 日本").c_str());
    check(platform::get_env("INTENTBODY_PLATFORM_CHECK") == std::optional<std::string>("Grüße 日本"),
          "get_env reads a non-ASCII value set with SetEnvironmentVariableW");
    SetEnvironmentVariableW(L"INTENTBODY_PLATFORM_CHECK", nullptr);
    check(!platform::get_env("INTENTBODY_PLATFORM_CHECK").has_value(), "get_env of an unset variable: nullopt");

    // --- thread names: SetThreadDescription, looked up at run time --------------------------------
    std::wstring seen;
    std::thread([&] {
        platform::set_current_thread_name("ib-check");
        using GetFn = HRESULT(WINAPI*)(HANDLE, PWSTR*);
        const auto get = reinterpret_cast<GetFn>(
            reinterpret_cast<void*>(GetProcAddress(GetModuleHandleW(L"kernel32.dll"), "GetThreadDescription")));
        PWSTR name = nullptr;
        if (get && SUCCEEDED(get(GetCurrentThread(), &name)) && name) {
            seen = name;
            LocalFree(name);
        }
    }).join();
    check(seen == L"ib-check", "set_current_thread_name: GetThreadDescription reads ib-check back");

    // --- this program's path (this_library_path of code linked into it) --------------------------
    const std::string self = platform::this_library_path();
    wchar_t buf[MAX_PATH * 4];
    const DWORD n = GetModuleFileNameW(nullptr, buf, DWORD(std::size(buf)));
    check(!self.empty() && self == intentbody::path_to_utf8(std::filesystem::path(std::wstring(buf, n))),
          "this_library_path is the module's UTF-16 name as UTF-8: " + self);

    // --- the config beside the library, its paths, the log file ----------------------------------
    const std::string fake_lib = platform::resolve_path(dir, "XrApiLayer_intentbody.dll");
    const std::string beside = platform::resolve_path(dir, "intentbody.json");
    const std::string log = platform::resolve_path(dir, "журнал ü.log");
    SetEnvironmentVariableW(L"INTENTBODY_CONFIG", nullptr);
    check(write_text(beside, "{\n  \"mode\": \"seated-intent\",\n  \"model\": \"Модели ü/modèle 模型.safetensors\",\n"
                             "  \"log_file\": \"журнал ü.log\",\n  \"record\": \"запись é.csv\"\n}\n"),
          "config written beside the library: " + beside);
    check(intentbody::layer::find_config_path(fake_lib) == beside, "find_config_path(library) finds the config beside it");
    std::vector<std::string> messages;
    const intentbody::layer::Config cfg = intentbody::layer::load_layer_config(fake_lib, &messages);
    for (const auto& m : messages) std::printf("  config message: %s\n", m.c_str());
    check(cfg.model == model, "the config's relative model path resolves beside it: " + cfg.model);
    check(cfg.record == rec, "the config's relative recording path resolves beside it: " + cfg.record);
    check(cfg.log_file == log, "the config's relative log_file resolves beside it: " + cfg.log_file);
    check(intentbody::layer::log_set_file(cfg.log_file), "log_set_file opens " + cfg.log_file);
    IB_INFO("platform check: a line for the log file");
    intentbody::layer::log_set_file("");
    check(read_text(log).find("platform check: a line for the log file") != std::string::npos, "the line is in the log file");
    // Without "model", the mode's shipped model in models/ beside the library (the installed layout).
    check(write_text(beside, "{ \"mode\": \"seated-intent\" }\n"), "config without a model");
    std::filesystem::create_directories(intentbody::path_from_utf8(platform::resolve_path(dir, "models")), ec);
    const std::string shipped = platform::resolve_path(dir, "models/seated-intent.safetensors");
    CopyFileW(wide(model_src).c_str(), wide(shipped).c_str(), FALSE);
    const intentbody::layer::Config installed = intentbody::layer::load_layer_config(fake_lib, nullptr);
    check(installed.model == shipped, "no model set: the shipped one in models/ beside the library: " + installed.model);

    std::fflush(stdout);
    std::printf("platform check: %d passed, %d failed, %d skipped\n", g_passed, g_failed, g_skipped);
    return g_failed ? 1 : 0;
}
