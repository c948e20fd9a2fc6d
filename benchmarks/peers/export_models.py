#!/usr/bin/python3
"""Exports one seed-regenerable two-network model (the make_golden.py weights) three ways and
times PyTorch on it:
  OUT/model.safetensors  IntentBody model file (for intentbody_bench, INTENTBODY_BENCH_MODEL)
  OUT/frame.onnx         both networks as one ONNX graph: (x, pose h/c, root h/c) -> (pose, root, h/c)
  OUT/reference.json     the first frames' outputs from PyTorch, to check ONNX Runtime against
Prints "pytorch_us <median us per frame>" for streamed frames at batch 1, one thread.
Run with Debian's python3-torch: /usr/bin/python3 benchmarks/peers/export_models.py --hidden 1000 --out DIR
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "reference"))
import make_golden as mg  # noqa: E402


class Frame(torch.nn.Module):
    """One estimator frame's networks: features -> pose -> root (root fed the predicted pose)."""

    def __init__(self, pose, root):
        super().__init__()
        self.pose, self.root = pose, root

    def forward(self, x, hp, cp, hr, cr):
        y, (hp2, cp2) = self.pose(x, (hp, cp))
        z, (hr2, cr2) = self.root(y, (hr, cr))
        return y, z, hp2, cp2, hr2, cr2


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hidden", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--frames", type=int, default=300, help="timed PyTorch frames")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(1)
    H = args.hidden
    pose, root = mg.Net(30, H, 75, 1), mg.Net(75, H, 3, 1)
    with torch.no_grad():
        mg.fill(pose, 0, 1, H)
        mg.fill(root, 100, 1, H)
    frame = Frame(pose, root).eval()

    tensors = {}
    for prefix, net in (("pose", pose), ("root", root)):
        for name, t in net.state_dict().items():
            tensors[f"{prefix}.{name}"] = t.numpy()
    desc = {"format_version": 1, "frame_rate_hz": 30.0, "feature_frame": "body", "rotation": "axis_angle",
            "feature_set": "paper30", "mode": "",
            "skeleton": {"names": mg.JOINT_NAMES, "parents": mg.PARENTS, "offsets": mg.OFFSETS},
            "provenance": {"generator": "benchmarks/peers/export_models.py", "hidden": H, "seed": 1}}
    mg.write_safetensors(os.path.join(args.out, "model.safetensors"), tensors, {"intentbody": json.dumps(desc)})

    x = torch.from_numpy(2.0 * mg.uniform(1, 1000, 30 * 8).reshape(8, 1, 1, 30))
    z = torch.zeros(1, 1, H)
    state = (z, z, z, z)
    with torch.no_grad():
        torch.onnx.export(frame, (x[0],) + state, os.path.join(args.out, "frame.onnx"), opset_version=14,
                          input_names=["x", "hp", "cp", "hr", "cr"],
                          output_names=["pose", "root", "hp_out", "cp_out", "hr_out", "cr_out"])
        ref = []
        for t in range(8):
            y, r, *state = frame(x[t], *state)
            ref.append({"x": x[t].flatten().tolist(), "pose": y.flatten().tolist(), "root": r.flatten().tolist()})
        with open(os.path.join(args.out, "reference.json"), "w") as f:
            json.dump(ref, f)
        state = (z, z, z, z)
        times = []
        for t in range(args.frames):
            a = time.perf_counter()
            y, r, *state = frame(x[t % 8], *state)
            times.append(time.perf_counter() - a)
    print(f"pytorch_us {1e6 * float(np.median(times[10:])):.1f}")


if __name__ == "__main__":
    main()
