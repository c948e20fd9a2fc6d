#include "cli.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>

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
        // "--name --other": the value is missing (not "--other"); callers see the fallback.
        if (args[i] == name && i + 1 < args.size()) return args[i + 1].rfind("--", 0) == 0 ? fallback : args[i + 1];
        if (args[i].rfind(eq, 0) == 0) return args[i].substr(eq.size());
    }
    return fallback;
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
        for (const auto& [name, cmd] : registry()) std::printf("  %-10s %s\n", name.c_str(), cmd.summary);
        return sub == "help" || sub == "--help" || sub == "-h" ? 0 : 2;
    }
    try {
        return registry()[sub].run(Args(argv + 2, argv + argc));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "intentbody %s: error: %s\n", sub.c_str(), e.what());
        return 1;
    }
}
