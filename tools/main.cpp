#include "cli.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <new>

namespace intentbody::cli {
namespace {
std::map<std::string, Command>& registry() {
    static std::map<std::string, Command> commands;
    return commands;
}
}  // namespace

bool register_command(const Command& cmd) {
    registry()[cmd.name] = cmd;
    return true;
}

std::string option(const Args& args, const std::string& name, const std::string& fallback) {
    const std::string eq = name + "=";
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == name) {
            // "--name --other" or "--name" last: the value is missing (it is not "--other").
            if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0)
                throw UsageError(name + ": expected a value after it");
            return args[i + 1];
        }
        if (args[i].rfind(eq, 0) == 0) return args[i].substr(eq.size());
    }
    return fallback;
}

namespace {
const std::string kAbsent = "\x01(absent)";  // no argument is this
std::string number_text(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}
}  // namespace

long long parse_int(const std::string& value, const std::string& what, long long lo, long long hi) {
    errno = 0;
    char* end = nullptr;
    const long long x = value.empty() ? 0 : std::strtoll(value.c_str(), &end, 10);
    if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || x < lo || x > hi)
        throw UsageError(what + " is '" + value + "', expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi));
    return x;
}

double parse_number(const std::string& value, const std::string& what, double lo, double hi) {
    errno = 0;
    char* end = nullptr;
    const double x = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(x) || !(x >= lo && x <= hi))
        throw UsageError(what + " is '" + value + "', expected a number from " + number_text(lo) + " to " +
                         number_text(hi));
    return x;
}

long long int_option(const Args& args, const std::string& name, long long fallback, long long lo, long long hi) {
    const std::string v = option(args, name, kAbsent);
    return v == kAbsent ? fallback : parse_int(v, name, lo, hi);
}

double number_option(const Args& args, const std::string& name, double fallback, double lo, double hi) {
    const std::string v = option(args, name, kAbsent);
    return v == kAbsent ? fallback : parse_number(v, name, lo, hi);
}

int usage_error(const char* usage) {
    std::fprintf(stderr, "%s", usage);
    return 2;
}

bool flag(const Args& args, const std::string& name) {
    return std::find(args.begin(), args.end(), name) != args.end();
}

}  // namespace intentbody::cli

int main(int argc, char** argv) {
    using namespace intentbody::cli;
    const std::string sub = argc > 1 ? argv[1] : "help";
    if (sub == "help" || sub == "--help" || sub == "-h" || !registry().count(sub)) {
        if (sub != "help" && sub != "--help" && sub != "-h")
            std::fprintf(stderr, "intentbody: unknown command '%s'\n", sub.c_str());
        std::printf("usage: intentbody <command> [options]\n\ncommands:\n");
        size_t width = 0;
        for (const auto& entry : registry()) width = std::max(width, entry.first.size());
        for (const auto& [name, cmd] : registry()) std::printf("  %-*s  %s\n", int(width), name.c_str(), cmd.summary);
        std::printf("\n`intentbody COMMAND --help` prints a command's options.\n");
        return sub == "help" || sub == "--help" || sub == "-h" ? 0 : 2;
    }
    const Command& cmd = registry()[sub];
    const Args args(argv + 2, argv + argc);
    if (flag(args, "--help") || flag(args, "-h")) {
        std::printf("%s", cmd.usage);
        return 0;
    }
    try {
        return cmd.run(args);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "intentbody %s: error: out of memory\n", sub.c_str());
        return 1;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "intentbody %s: %s\n", sub.c_str(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "intentbody %s: error: %s\n", sub.c_str(), e.what());
        return 1;
    }
}
