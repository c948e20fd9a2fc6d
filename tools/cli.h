// The `intentbody` command line: subcommands register themselves with INTENTBODY_COMMAND, each
// with one table of its options (a Spec) from which parsing, range checks and `--help` all come.
//
// Why a small parser of our own and not CLI11: the commands need exactly five option types
// (flag, text, choice, whole number, number with a range) and messages the tests and users
// already rely on ("--builtin is 'abc', expected a whole number from 0 to 1000", "--mode: expected
// a value after it" for "--mode --other", exit 2 for usage and 1 for failures, `--help` anywhere);
// CLI11 words each of these differently, so every option would carry a custom validator and the
// app a custom formatter and failure handler, i.e. as much code as this parser, plus a new
// dependency (not in the bootstrap list or on CI images) and a header-only library of ~10k lines
// compiled into every cmd_*.cpp on a 2-core build. This parser is one table per command, ~300 lines.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace intentbody::cli {

using Args = std::vector<std::string>;

enum class Type { kFlag, kText, kChoice, kInt, kNumber };

// One option, declared once. Build it with flag(), text(), choice(), integer() or number() below,
// then .fallback(x) for its default, .otherwise("...") to say what its absence means when that is
// not one value (the command then reads it only when given()), and .needed() when it must be given. The default is kept as it
// would be typed and parsed like a given value, so `--help` shows exactly the value used.
struct Option {
    std::string name;   // "--smoothing"
    Type type = Type::kFlag;
    std::string value;  // what follows it in --help ("S", "DIR"); empty for a flag
    std::string help;   // what it does; lines after a '\n' are indented under the first
    std::optional<std::string> default_text;  // none: absent means not given
    std::string default_note;                 // no default_text: what absent means, for --help
    double lo = 0, hi = 0;                    // kInt, kNumber: the accepted range
    std::vector<std::string> choices;         // kChoice
    bool required = false;

    template <class T>
        requires std::is_arithmetic_v<T>
    Option fallback(T x) const {  // kInt (a whole number), kNumber
        return fallback_number(double(x));
    }
    Option fallback(const std::string& x) const;
    Option fallback(const char* x) const { return fallback(std::string(x)); }
    Option otherwise(std::string note) const;
    Option needed() const;

private:
    Option fallback_number(double x) const;
};

Option flag(std::string name, std::string help);
Option text(std::string name, std::string value, std::string help);
Option choice(std::string name, std::vector<std::string> choices, std::string help);
Option integer(std::string name, std::string value, long long lo, long long hi, std::string help);
Option number(std::string name, std::string value, double lo, double hi, std::string help);

// A command's (or a subcommand's) options and the text of its `--help`.
struct Spec {
    std::string name{};                     // "eval"; a subcommand's own word ("retarget")
    std::vector<std::string> positional{};  // required words that are not options ("FILE.bvh")
    std::vector<Option> options{};
    std::string about{};  // the lines after the synopsis ("  Runs ...\n"), may be empty
    // The synopsis forms after "intentbody " when they are not just "NAME POSITIONAL --required X
    // [options]" (which is made from the table when this is empty).
    std::vector<std::string> forms{};
    std::vector<Spec> subcommands{};  // `intentbody bvh info|retarget|check`: the first word picks one
};

// Throws std::logic_error when a table breaks its own rules: a name twice, a default that is not
// of its option's type and range, a required option with a default.
void check_table(const Spec& spec);

// The `--help` text of a command: "usage: intentbody NAME ...", the about text, the options.
std::string help_text(const Spec& spec);

// A command line checked against a Spec: every option known, every value of its type and range.
class Parsed {
public:
    const Args& args() const { return args_; }        // as given
    const std::string& subcommand() const { return sub_; }
    const std::vector<std::string>& positional() const { return positional_; }
    bool given(const std::string& name) const;        // on the command line
    bool flag(const std::string& name) const;
    std::string text(const std::string& name) const;  // kText, kChoice: the value, the default or ""
    // kInt, kNumber: the value or the default; one without a default must be given() (else
    // std::logic_error, a bug in the command).
    long long integer(const std::string& name) const;
    double number(const std::string& name) const;

private:
    friend Parsed parse(const Spec& spec, const Args& args);
    struct Value {
        const Option* option = nullptr;
        bool given = false, present = false;  // present: given or defaulted
        std::string text;
        double number = 0;
        long long integer = 0;
    };
    const Value& at(const std::string& name, Type type) const;
    Args args_;
    std::string sub_;
    std::vector<std::string> positional_;
    std::map<std::string, Value> values_;
};

// Throws UsageError for an unknown option (naming the closest known one), a missing or malformed
// value, a value out of range, a missing required option or word, or an unexpected word.
Parsed parse(const Spec& spec, const Args& args);

// A command line that is off: main prints the usage (when `show_usage`), then "intentbody CMD:
// MESSAGE" (when there is one), and exits with 2.
struct UsageError : std::invalid_argument {
    explicit UsageError(const std::string& message, bool show_usage = false)
        : std::invalid_argument(message), show_usage(show_usage) {}
    bool show_usage;
};
// A command's answer to a combination of options it cannot run (the usage, then `message`).
[[noreturn]] void usage_error(const std::string& message = "");

// The checks of integer() and number() for a value taken from elsewhere (`what` names it in the
// message): "WHAT is 'VALUE', expected a whole number from LO to HI" (or "a number").
long long parse_int(const std::string& value, const std::string& what, long long lo, long long hi);
double parse_number(const std::string& value, const std::string& what, double lo, double hi);

// The closest of `known` to `word` by edit distance (for "did you mean"), "" when none is close.
std::string closest(const std::string& word, const std::vector<std::string>& known);
// Now, UTC, as "2026-12-18T10:37:00Z": the date commands write into what they make.
std::string utc_now();

using CommandFn = int (*)(const Parsed& args);

struct Command {
    const char* summary;  // one line for `intentbody help`
    const Spec* spec;     // its name and options; `intentbody NAME --help` prints help_text(*spec)
    CommandFn run;
};

bool register_command(const Command& cmd);

}  // namespace intentbody::cli

#define INTENTBODY_CLI_CAT2(a, b) a##b
#define INTENTBODY_CLI_CAT(a, b) INTENTBODY_CLI_CAT2(a, b)
// SPEC: a Spec defined above it in the same file (so constructed before this registers it).
#define INTENTBODY_COMMAND(SUMMARY, SPEC, FN)                                              \
    static const bool INTENTBODY_CLI_CAT(intentbody_cmd_registered_, __LINE__) =           \
        ::intentbody::cli::register_command(::intentbody::cli::Command{SUMMARY, &(SPEC), FN})
