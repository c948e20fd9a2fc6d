// The `intentbody` command line: subcommands register themselves with INTENTBODY_COMMAND.
#pragma once
#include <string>
#include <vector>

namespace intentbody::cli {

using Args = std::vector<std::string>;
using CommandFn = int (*)(const Args& args);  // args exclude the program and subcommand names

struct Command {
    const char* name;
    const char* summary;  // one line for `intentbody help`
    CommandFn run;
};

bool register_command(const Command& cmd);

// Small argument helpers shared by the subcommands.
// Value of "--name VALUE" (or "--name=VALUE"); `fallback` when absent or when the next argument is
// another option ("--name --other").
std::string option(const Args& args, const std::string& name, const std::string& fallback = "");
bool flag(const Args& args, const std::string& name);

}  // namespace intentbody::cli

#define INTENTBODY_CLI_CAT2(a, b) a##b
#define INTENTBODY_CLI_CAT(a, b) INTENTBODY_CLI_CAT2(a, b)
#define INTENTBODY_COMMAND(NAME, SUMMARY, FN)                                              \
    static const bool INTENTBODY_CLI_CAT(intentbody_cmd_registered_, __LINE__) =           \
        ::intentbody::cli::register_command(::intentbody::cli::Command{NAME, SUMMARY, FN})
