// intentbody bench-train [options] (kSpec below: sizes, batch, chunk length, steps, threads, peer)
// Training throughput (frames/s: batch * steps per optimisation step) of the pose-network shape
// (30 -> LSTM(H) -> 75: forward, MSE, truncated BPTT, clip, Adam), beside PyTorch 1.13
// (tools/reference/train_throughput.py, same model, batch, chunk length and thread count) run in
// the same invocation, and the ratio.
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "estimator/text_util.h"
#include "training/train_lstm.h"
#include "training/train_rng.h"

#ifdef _WIN32
#define INTENTBODY_POPEN _popen
#define INTENTBODY_PCLOSE _pclose
#else
#define INTENTBODY_POPEN popen
#define INTENTBODY_PCLOSE pclose
#endif

namespace {

using namespace intentbody;

double ours(int hidden, int batch, int steps, int iters, int threads) {
    NetworkWeights net = init_network(30, hidden, 1, 75, 1);
    LstmTrainer trainer(net, AdamOptions{}, threads);
    TrainRng rng(2);
    SequenceChunk c;
    c.steps = steps;
    c.batch = batch;
    c.inputs.resize(30, steps * batch);
    c.targets.resize(75, steps * batch);
    for (Eigen::Index i = 0; i < c.inputs.size(); ++i) c.inputs.data()[i] = rng.normal();
    for (Eigen::Index i = 0; i < c.targets.size(); ++i) c.targets.data()[i] = rng.normal();
    StreamState s = zero_state(net, batch);
    trainer.train_step(c, s);  // warm-up: buffers sized, caches warm
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < iters; ++i) trainer.train_step(c, s);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return double(iters) * batch * steps / dt;
}

// Runs the PyTorch peer; -1 when it cannot run (no torch), with the reason on stderr.
double peer(const std::string& python, int hidden, int batch, int steps, int iters, int threads) {
    std::ostringstream cmd;
    cmd << python << " " << INTENTBODY_SOURCE_DIR << "/tools/reference/train_throughput.py --hidden " << hidden
        << " --batch " << batch << " --steps " << steps << " --iters " << iters << " --warmup 1 --threads " << threads
        << " 2>&1";
    FILE* p = INTENTBODY_POPEN(cmd.str().c_str(), "r");
    if (!p) return -1.0;
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int rc = INTENTBODY_PCLOSE(p);
    double fps = -1.0;
    const size_t at = out.rfind("frames_per_s ");
    if (rc == 0 && at != std::string::npos) {
        char* end = nullptr;
        const double v = std::strtod(out.c_str() + at + 13, &end);
        if (end != out.c_str() + at + 13 && v > 0) fps = v;
    }
    if (fps < 0) std::fprintf(stderr, "bench-train: PyTorch peer failed (%s):\n%s\n", cmd.str().c_str(), out.c_str());
    return fps;
}

// Optimisation steps timed without --iters, enough for a stable figure; PyTorch's generic-BLAS
// build is slow at large H.
struct Iters {
    int ours, peer;
};
constexpr int kLargeH = 512;
constexpr Iters kItersSmallH{30, 10}, kItersLargeH{6, 2};

const cli::Spec kSpec{
    .name = "bench-train",
    .options = {
        cli::text("--hidden", "H,H,...", "LSTM sizes, one row each").fallback("256,1000"),
        cli::integer("--batch", "N", 1, 4096, "sequences per optimisation step").fallback(32),
        cli::integer("--steps", "N", 1, 4096, "frames per sequence chunk").fallback(32),
        cli::integer("--iters", "N", 1, 1000000,
                     "optimisation steps timed")
            .otherwise(strprintf("%d ours and %d PyTorch, %d and %d for H >= %d", kItersSmallH.ours, kItersSmallH.peer,
                                 kItersLargeH.ours, kItersLargeH.peer, kLargeH)),
        cli::integer("--threads", "N", 1, 256, "threads of both").fallback(2),
        cli::flag("--no-peer", "ours only"),
        cli::text("--python", "PYTHON", "the Python with PyTorch that runs the peer").fallback("/usr/bin/python3"),
    },
    .about =
        "  Training throughput (frames/s) of the pose-network shape 30 -> LSTM(H) -> 75, ours beside\n"
        "  PyTorch 1.13 (same model, batch, chunk length and threads) in one run, and the ratio.\n",
};

int run_bench_train(const cli::Parsed& args) {
    std::vector<int> hidden;
    std::stringstream hs(args.text("--hidden"));
    for (std::string h; std::getline(hs, h, ',');) hidden.push_back(int(cli::parse_int(h, "--hidden entry", 1, 4096)));
    if (hidden.empty()) throw cli::UsageError("--hidden: expected sizes like 256,1000");
    const int batch = int(args.integer("--batch"));
    const int steps = int(args.integer("--steps"));
    const int threads = int(args.integer("--threads"));
    const int iters = args.given("--iters") ? int(args.integer("--iters")) : 0;  // 0: per-H defaults
    const std::string python = args.text("--python");
    const bool with_peer = !args.flag("--no-peer");
    std::printf("training throughput, pose-network shape 30 -> LSTM(H) -> 75, batch %d, chunk %d frames, %d threads\n",
                batch, steps, threads);
    std::printf("%6s %16s %16s %8s\n", "H", "intentbody f/s", "PyTorch f/s", "ratio");
    for (int h : hidden) {
        const Iters fallback = h >= kLargeH ? kItersLargeH : kItersSmallH;
        const int it_ours = iters ? iters : fallback.ours;
        const int it_peer = iters ? iters : fallback.peer;
        const double a = ours(h, batch, steps, it_ours, threads);
        const double b = with_peer ? peer(python, h, batch, steps, it_peer, threads) : -1.0;
        if (b > 0) std::printf("%6d %16.0f %16.0f %7.1fx\n", h, a, b, a / b);
        else std::printf("%6d %16.0f %16s %8s\n", h, a, "-", "-");
        std::fflush(stdout);
    }
    return 0;
}

INTENTBODY_COMMAND("training throughput beside PyTorch (frames/s)", kSpec, run_bench_train);

}  // namespace
