#include <cstdio>

#include "cli.h"

namespace {
int run_version(const intentbody::cli::Args&) {
    std::printf("intentbody 0.1.0\n");
    return 0;
}
INTENTBODY_COMMAND("version", "print the version", "usage: intentbody version\n", run_version);
}  // namespace
