#!/usr/bin/python3
"""PyTorch peer of `intentbody bench-train`: training throughput of the same network.

Same model (input -> nn.LSTM(H, layers) -> nn.Linear -> output), same batch and sequence length,
same step (forward, MSE, backward through the chunk, gradient-norm clip, Adam), the recurrent
state carried between chunks and detached (truncated BPTT), as intentbody's trainer does.
Run with Debian's python3-torch: /usr/bin/python3 tools/reference/train_throughput.py --hidden 256
Prints one line: "frames_per_s <value>".
"""
import argparse
import time

import torch


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--layers", type=int, default=1)
    ap.add_argument("--input", type=int, default=30)
    ap.add_argument("--output", type=int, default=75)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--steps", type=int, default=64)
    ap.add_argument("--iters", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(1)
    lstm = torch.nn.LSTM(a.input, a.hidden, a.layers)
    fc = torch.nn.Linear(a.hidden, a.output)
    params = list(lstm.parameters()) + list(fc.parameters())
    opt = torch.optim.Adam(params, lr=1e-3)
    x = torch.randn(a.steps, a.batch, a.input)
    y = torch.randn(a.steps, a.batch, a.output)
    state = None
    for i in range(a.warmup + a.iters):
        if i == a.warmup:
            t0 = time.perf_counter()
        out, (h, c) = lstm(x, state)
        loss = torch.nn.functional.mse_loss(fc(out), y)
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 1.0)
        opt.step()
        state = (h.detach(), c.detach())
    dt = time.perf_counter() - t0
    print("frames_per_s %.1f" % (a.iters * a.batch * a.steps / dt))


if __name__ == "__main__":
    main()
