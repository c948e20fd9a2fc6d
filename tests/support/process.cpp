#include "support/process.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

extern char** environ;

namespace testing_support {

namespace {
bool scrubbed(const std::string& key) {
    for (const char* p : {"XR_", "XDG_", "INTENTBODY_", "DISABLE_XR_"})
        if (key.rfind(p, 0) == 0) return true;
    return key == "HOME";
}

// Removes the run directories at exit when every test passed (kept for a look otherwise, or with
// INTENTBODY_KEEP_TEST_DIRS=1).
struct TempDirs {
    std::vector<std::string> dirs;
    ~TempDirs() {
        const auto* unit = ::testing::UnitTest::GetInstance();
        if (std::getenv("INTENTBODY_KEEP_TEST_DIRS") || !unit || !unit->Passed()) return;
        std::error_code ec;
        for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
};
TempDirs g_temp_dirs;

}  // namespace

std::string make_temp_dir(const std::string& tag) {
    std::random_device rd;
    const auto base = std::filesystem::temp_directory_path();
    for (int i = 0; i < 100; ++i) {
        const auto p = base / ("intentbody-" + tag + "-" + std::to_string(rd()));
        if (std::filesystem::create_directory(p)) {
            g_temp_dirs.dirs.push_back(p.string());
            return p.string();
        }
    }
    throw std::runtime_error("cannot create a temp dir");
}

std::string read_text(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary);
    f << text;
}

bool exists(const std::string& path) { return std::filesystem::exists(path); }

int count_lines_starting(const std::string& text, const std::string& prefix) {
    int n = 0;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(prefix, 0) == 0) ++n;
    return n;
}

ProcessResult run_process(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                          const std::string& work_dir, int timeout_s) {
    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e) {
        const std::string kv = *e;
        const std::string key = kv.substr(0, kv.find('='));
        // A variable given in `env` replaces the inherited one (with both, getenv finds the first).
        if (!scrubbed(key) && !env.count(key)) env_strings.push_back(kv);
    }
    for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
    std::vector<char*> envp, args;
    for (auto& s : env_strings) envp.push_back(s.data());
    envp.push_back(nullptr);
    std::vector<std::string> argv_copy = argv;
    for (auto& s : argv_copy) args.push_back(s.data());
    args.push_back(nullptr);
    const std::string out_path = work_dir + "/child.stdout", err_path = work_dir + "/child.stderr";
    int in_pipe[2];
    if (pipe(in_pipe) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid == 0) {
        const int o = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(in_pipe[0], 0);
        dup2(o, 1);
        dup2(e, 2);
        close(in_pipe[1]);
        if (chdir(work_dir.c_str()) != 0) _exit(126);
        execve(args[0], args.data(), envp.data());
        _exit(127);
    }
    close(in_pipe[0]);
    ProcessResult res;
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
    for (;;) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            res.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    close(in_pipe[1]);  // stdin stays open until here
    if (!res.timed_out && WIFEXITED(status)) res.exit_code = WEXITSTATUS(status);
    res.out = read_text(out_path);
    res.err = read_text(err_path);
    return res;
}

}  // namespace testing_support
