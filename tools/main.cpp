// `intentbody COMMAND [options]`: looks the command up, answers --help from its option table,
// parses the command line against that table and runs it; exit 2 for a usage error, 1 for a failure.
#include "cli.h"

#include <algorithm>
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
    // A table that breaks its own rules stops the program at start-up (so any test run finds it),
    // not only when that command runs.
    try {
        check_table(*cmd.spec);
    } catch (const std::logic_error& e) {
        std::fprintf(stderr, "intentbody: %s\n", e.what());
        std::abort();
    }
    registry()[cmd.spec->name] = cmd;
    return true;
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
    if (std::find(args.begin(), args.end(), "--help") != args.end() || std::find(args.begin(), args.end(), "-h") != args.end()) {
        std::printf("%s", help_text(*cmd.spec).c_str());
        return 0;
    }
    try {
        return cmd.run(parse(*cmd.spec, args));
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "intentbody %s: error: out of memory\n", sub.c_str());
        return 1;
    } catch (const UsageError& e) {
        if (e.show_usage) std::fprintf(stderr, "%s", help_text(*cmd.spec).c_str());
        if (*e.what()) std::fprintf(stderr, "intentbody %s: %s\n", sub.c_str(), e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "intentbody %s: error: %s\n", sub.c_str(), e.what());
        return 1;
    }
}
