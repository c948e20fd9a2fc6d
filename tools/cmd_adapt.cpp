// intentbody adapt --model BASE.safetensors --data SESSION --out USER.adapt.safetensors
//                  [--config CONFIG.json] [--fit inputs|readouts|both] [--adapter-steps N] [--json]
// Adapts a model to one user from a session of their own data (training/adapt.h): an input adapter
// and the readouts fit on part of the session, checked on the rest, refused when they make it worse. The result
// is an adaptation file beside the base model (model_file.h); --config points the layer at it.
#include <cstdio>

#include "adapt_run.h"
#include "cli.h"
#include "training/train_clips.h"

namespace {

using namespace intentbody;

const cli::Spec kSpec{
    .name = "adapt",
    .options = {
        cli::text("--model", "BASE.safetensors", "the model to adapt").needed(),
        cli::text("--data", "DIR|builtin:MODE[:N[:SEED[:OPS]]]",
                  "the user's session: their recordings and the targets they watched").needed(),
        cli::text("--out", "USER.adapt.safetensors", "the adaptation (not written when it is refused)").needed(),
        cli::text("--config", "CONFIG.json",
                  "set \"adaptation\" in that layer config file to --out (created when missing; other keys kept)"),
        cli::text("--fit", "inputs|readouts|both", "what is fit to the user (training/adapt.h); default both"),
        cli::integer("--adapter-steps", "N", 1, 10000, "optimisation steps of the input adapter")
            .fallback(AdaptOptions{}.input_iterations),
        cli::flag("--json", "print the result as a JSON object"),
    },
    .about =
        "  Fits the model to one user's session (training/adapt.h): an input adapter (a gain and an offset\n"
        "  per tracked axis, how far they lean, reach and turn), then the two readouts on it. Writes the\n"
        "  result to an adaptation file that the layer loads beside the model (config key \"adaptation\"; a\n"
        "  running app picks up a new one within a second). A quarter of the session's clips is kept back\n"
        "  to check: it chooses between the adapter alone and with the readouts, and an adaptation that\n"
        "  does not lower their MPJPE is refused (exit code 3, nothing written).\n",
};

int run_adapt(const cli::Parsed& args) {
    const std::string model_path = args.text("--model"), data = args.text("--data");
    AdaptOptions options;
    if (const std::string fit = args.text("--fit"); !fit.empty() && !parse_adapt_fit(fit, &options.fit))
        throw cli::UsageError("--fit: expected inputs, readouts or both, found '" + fit + "'");
    options.input_iterations = int(args.integer("--adapter-steps"));
    const cli::AdaptRun run = cli::adapt_and_save(model_path, load_model(model_path), load_clips(data), data,
                                                  args.text("--out"), args.text("--config"), options);
    if (args.flag("--json"))
        std::printf("%s\n", run.report.dump(2).c_str());
    else
        cli::print_adapt_run(run);
    return run.accepted ? 0 : 3;
}

INTENTBODY_COMMAND("adapt a model to one user from a session of their own data", kSpec, run_adapt);

}  // namespace
