// The `intentbody` command line: subcommands register themselves with INTENTBODY_COMMAND.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace intentbody::cli {

using Args = std::vector<std::string>;
using CommandFn = int (*)(const Args& args);  // args exclude the program and subcommand names

struct Command {
    const char* name;
    const char* summary;  // one line for `intentbody help`
    const char* usage;    // `intentbody NAME --help` (stdout, exit 0) and usage errors (stderr, exit 2)
    CommandFn run;
};

bool register_command(const Command& cmd);
// Prints `usage` to stderr and returns 2: a command's answer to a command line it cannot run.
int usage_error(const char* usage);

// A command line that is off: main prints "intentbody CMD: MESSAGE" and exits with 2 (as for usage).
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// Small argument helpers shared by the subcommands.
// Value of "--name VALUE" (or "--name=VALUE"); `fallback` when absent. Throws UsageError
// "--name: expected a value after it" when the option is last or followed by another option
// ("--name --other").
std::string option(const Args& args, const std::string& name, const std::string& fallback = "");
bool flag(const Args& args, const std::string& name);
// Numeric options: `fallback` when absent; a value that is not a number (all of it) or is outside
// [lo, hi] throws UsageError "--name is 'VALUE', expected a whole number from LO to HI" (or "a number").
long long int_option(const Args& args, const std::string& name, long long fallback, long long lo, long long hi);
double number_option(const Args& args, const std::string& name, double fallback, double lo, double hi);
// The same checks for a value taken from elsewhere (`what` names it in the message).
long long parse_int(const std::string& value, const std::string& what, long long lo, long long hi);
double parse_number(const std::string& value, const std::string& what, double lo, double hi);

}  // namespace intentbody::cli

#define INTENTBODY_CLI_CAT2(a, b) a##b
#define INTENTBODY_CLI_CAT(a, b) INTENTBODY_CLI_CAT2(a, b)
#define INTENTBODY_COMMAND(NAME, SUMMARY, USAGE, FN)                                       \
    static const bool INTENTBODY_CLI_CAT(intentbody_cmd_registered_, __LINE__) =           \
        ::intentbody::cli::register_command(::intentbody::cli::Command{NAME, SUMMARY, USAGE, FN})
