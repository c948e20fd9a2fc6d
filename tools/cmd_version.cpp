#include <cstdio>

#include "cli.h"

namespace {
const intentbody::cli::Spec kSpec{.name = "version"};
int run_version(const intentbody::cli::Parsed&) {
    std::printf("intentbody 0.1.0\n");
    return 0;
}
INTENTBODY_COMMAND("print the version", kSpec, run_version);
}  // namespace
