// Runs a child process with a controlled environment (the test's own environment minus every
// XR_*, XDG_*, INTENTBODY_*, DISABLE_XR_* and HOME variable, plus the given ones), stdout and
// stderr to files, and a stdin pipe that stays open until the child exits (hello_xr quits on EOF).
#pragma once
#include <map>
#include <string>
#include <vector>

namespace testing_support {

struct ProcessResult {
    int exit_code = -1;   // -1 when it did not exit normally (signal) or timed out
    bool timed_out = false;
    std::string out, err;  // the captured stdout and stderr
};

ProcessResult run_process(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                          const std::string& work_dir, int timeout_s = 120);

// A fresh directory under the system temp dir.
std::string make_temp_dir(const std::string& tag);
std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);
bool exists(const std::string& path);
// Lines of `text` starting with `prefix`.
int count_lines_starting(const std::string& text, const std::string& prefix);

}  // namespace testing_support
