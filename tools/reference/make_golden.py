#!/usr/bin/python3
"""PyTorch reference for the C++ estimator networks (estimator/network.h).

Builds the pose network (features -> nn.LSTM(H) -> nn.Linear -> pose) and the root network
(pose -> nn.LSTM(H) -> nn.Linear -> 3) with torch.nn modules, fills them with seed-regenerable
weights (splitmix64, mirrored by tests/support/lstm_reference.h), streams T frames through them
(the root network is fed the pose network's output, as at run time), and writes:
  <name>.golden.safetensors : input [T, in], pose_output [T, pose], root_output [T, 3]
  <name>.safetensors        : the model itself in the IntentBody model format (unless --no-model),
                              with its first 4 frames as check.* reference tensors
Reference outputs are computed in float64 from the float32 weights, so they are the exact values
the float32 C++ code approximates.

Run with Debian's python3-torch:  /usr/bin/python3 tools/reference/make_golden.py --help
"""
import argparse
import json
import struct

import numpy as np
import torch

MASK = (1 << 64) - 1
JOINT_NAMES = ["Hips", "Spine", "Spine1", "Spine2", "Neck", "Head", "HeadTop_End",
               "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
               "RightShoulder", "RightArm", "RightForeArm", "RightHand",
               "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "LeftToe_End",
               "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "RightToe_End"]
PARENTS = [-1, 0, 1, 2, 3, 4, 5, 3, 7, 8, 9, 3, 11, 12, 13, 0, 15, 16, 17, 18, 0, 20, 21, 22, 23]
OFFSETS = [[0, .95, 0], [0, .10, 0], [0, .12, 0], [0, .12, 0], [0, .14, 0], [0, .10, 0], [0, .22, 0],
           [-.06, .10, 0], [-.12, 0, 0], [-.28, 0, 0], [-.26, 0, 0],
           [.06, .10, 0], [.12, 0, 0], [.28, 0, 0], [.26, 0, 0],
           [-.09, -.05, 0], [0, -.43, 0], [0, -.40, 0], [0, -.05, -.13], [0, -.02, -.06],
           [.09, -.05, 0], [0, -.43, 0], [0, -.40, 0], [0, -.05, -.13], [0, -.02, -.06]]


def uniform(seed, stream, n):
    """n values in [-1, 1), exactly representable in float32: splitmix64(seed, stream, i)."""
    with np.errstate(over="ignore"):
        i = np.arange(n, dtype=np.uint64)
        z = (np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15) + (np.uint64(stream) << np.uint64(40)) + i) & np.uint64(MASK)
        z = z + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return ((z >> np.uint64(40)).astype(np.float64) / float(1 << 23) - 1.0).astype(np.float32)


class Net(torch.nn.Module):
    def __init__(self, n_in, hidden, n_out, layers):
        super().__init__()
        self.lstm = torch.nn.LSTM(n_in, hidden, num_layers=layers)
        self.fc = torch.nn.Linear(hidden, n_out)
        self.register_buffer("in_mean", torch.zeros(n_in))
        self.register_buffer("in_std", torch.ones(n_in))
        self.register_buffer("out_mean", torch.zeros(n_out))
        self.register_buffer("out_std", torch.ones(n_out))

    def forward(self, x, state=None):  # x [T, 1, in]
        y, state = self.lstm((x - self.in_mean) / self.in_std, state)
        return self.fc(y) * self.out_std + self.out_mean, state


def tensor_order(layers):
    names = []
    for l in range(layers):
        names += [f"lstm.weight_ih_l{l}", f"lstm.weight_hh_l{l}", f"lstm.bias_ih_l{l}", f"lstm.bias_hh_l{l}"]
    return names + ["fc.weight", "fc.bias", "in_mean", "in_std", "out_mean", "out_std"]


def fill(net, prefix_stream, seed, hidden):
    """Stream id = prefix_stream + index in tensor_order(); the C++ test regenerates the same."""
    k = 1.0 / np.sqrt(hidden)
    state = net.state_dict()
    for idx, name in enumerate(tensor_order(net.lstm.num_layers)):
        t = state[name]
        u = uniform(seed, prefix_stream + idx, t.numel()).reshape(tuple(t.shape))
        if name.endswith("_std"):
            v = 1.0 + 0.5 * u
        elif name == "in_mean":
            v = u
        elif name == "out_mean":
            v = 0.1 * u
        else:
            v = np.float32(k) * u
        t.copy_(torch.from_numpy(v.astype(np.float32)))


def write_safetensors(path, tensors, metadata=None):
    header, blobs, off = {}, [], 0
    if metadata:
        header["__metadata__"] = metadata
    for name, arr in tensors.items():
        a = np.ascontiguousarray(arr, dtype="<f4")
        header[name] = {"dtype": "F32", "shape": list(a.shape), "data_offsets": [off, off + a.nbytes]}
        blobs.append(a.tobytes())
        off += a.nbytes
    h = json.dumps(header).encode()
    h += b" " * ((8 - (8 + len(h)) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hidden", type=int, required=True)
    ap.add_argument("--layers", type=int, default=1, help="stacked LSTM layers (both networks)")
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--name", required=True, help="output path without extension")
    ap.add_argument("--no-model", action="store_true", help="write only the golden (the test regenerates weights)")
    args = ap.parse_args()
    torch.manual_seed(0)
    n_in, n_pose = 30, 75
    pose = Net(n_in, args.hidden, n_pose, args.layers)
    root = Net(n_pose, args.hidden, 3, args.layers)
    with torch.no_grad():
        fill(pose, 0, args.seed, args.hidden)
        fill(root, 100, args.seed, args.hidden)
        x = torch.from_numpy(2.0 * uniform(args.seed, 1000, args.frames * n_in).reshape(args.frames, 1, n_in))
        p64, r64 = pose.double(), root.double()
        ps, rs, pose_out, root_out = None, None, [], []
        for t in range(args.frames):  # streamed one frame at a time, like LstmNetwork::step
            y, ps = p64(x[t:t + 1].double(), ps)
            z, rs = r64(y, rs)
            pose_out.append(y[0, 0].numpy())
            root_out.append(z[0, 0].numpy())
        write_safetensors(args.name + ".golden.safetensors", {
            "input": x[:, 0].numpy(),
            "pose_output": np.stack(pose_out).astype(np.float32),
            "root_output": np.stack(root_out).astype(np.float32)},
            {"generator": "tools/reference/make_golden.py", "hidden": str(args.hidden),
             "layers": str(args.layers), "seed": str(args.seed), "torch": torch.__version__})
        if not args.no_model:
            tensors = {}
            for prefix, net in (("pose", pose.float()), ("root", root.float())):
                for name, t in net.state_dict().items():
                    tensors[f"{prefix}.{name}"] = t.numpy()
            # Reference frames the loader replays (estimator/model_file.h): PyTorch's own outputs.
            tensors["check.input"] = x[:4, 0].numpy()
            tensors["check.pose_output"] = np.stack(pose_out[:4]).astype(np.float32)
            tensors["check.root_output"] = np.stack(root_out[:4]).astype(np.float32)
            desc = {"format_version": 1, "frame_rate_hz": 30.0, "feature_frame": "body", "rotation": "axis_angle",
                    "feature_set": "paper30", "mode": "",
                    "skeleton": {"names": JOINT_NAMES, "parents": PARENTS, "offsets": OFFSETS},
                    "provenance": {"generator": "tools/reference/make_golden.py", "seed": args.seed,
                                   "torch": torch.__version__}}
            write_safetensors(args.name + ".safetensors", tensors, {"intentbody": json.dumps(desc)})


if __name__ == "__main__":
    main()
