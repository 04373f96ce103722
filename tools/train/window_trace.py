#!/usr/bin/python3
"""One benchmark window, frame by frame: where the ground truth, SLERP and each model put some joints.

  /usr/bin/python3 tools/train/window_trace.py dataset-1_walk_proud_002 3 build/train/ckpt_rot/full_rot_ema.safetensors
  /usr/bin/python3 tools/train/window_trace.py TAKE WINDOW MODEL... --length 45 --joints Hand_L Hand_R --coords x z

TAKE is (part of) a test take's name, WINDOW the index of one of its evaluate.py benchmark windows
(starts every 40 frames), MODEL as evaluate.py takes it (A+B: an ensemble). Prints the global
position (meters, the canonical frame: the last context frame's Hips at the origin facing +z) of each
joint and coordinate every --every frames from two frames before the gap to the target, and each
method's L2P on the window. Where group_breakdown.py says which takes lose, this shows how.
"""
import argparse
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import evaluate as E  # noqa: E402
import windows as W  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("take")
    ap.add_argument("window", type=int)
    ap.add_argument("models", nargs="*")
    ap.add_argument("--length", type=int, default=30, help="frames to generate (5..70)")
    ap.add_argument("--joints", nargs="+", default=["Foot_L", "Foot_R"])
    ap.add_argument("--coords", nargs="+", choices=["x", "y", "z"], default=["y", "z"])
    ap.add_argument("--every", type=int, default=2)
    ap.add_argument("--test", default="build/train/bandai_test.npz")
    a = ap.parse_args()
    torch.set_num_threads(1)
    if not W.MIN_TRANSITION <= a.length <= W.MAX_TRANSITION:
        ap.error(f"--length must be in {W.MIN_TRANSITION}..{W.MAX_TRANSITION}")
    for j in a.joints:
        if j not in B.JOINTS:
            ap.error(f"--joints: no joint {j} (joints: {', '.join(B.JOINTS)})")
    models = E.load_models(a.models)
    z = np.load(a.test, allow_pickle=False)
    takes = W.Takes(z, parts={"repeat", "unseen"})
    hits = [i for i, name in enumerate(takes.names) if a.take in name]
    if len(hits) != 1:
        print(f"window_trace: {len(hits)} test takes match {a.take!r}; give one", file=sys.stderr)
        return 2
    s0, n0 = takes.take_start[hits[0]], takes.take_len[hits[0]]
    starts = E.benchmark_starts(takes)
    own = starts[(starts >= s0) & (starts < s0 + n0)]
    if not 0 <= a.window < len(own):
        print(f"window_trace: {takes.names[hits[0]]} has {len(own)} benchmark windows (0..{len(own) - 1})", file=sys.stderr)
        return 2
    win = next(E.window_batches(takes, own[a.window:a.window + 1], a.length))
    methods = [("ground truth", (win.q, win.h))] + list(E.methods_for(win, models).items())
    frames = list(range(W.CONTEXT - 2, W.CONTEXT + a.length + 1, a.every))
    print(f"{takes.names[hits[0]]}, window {a.window} (take frames {own[a.window] - s0}..{own[a.window] - s0 + W.CONTEXT + a.length}), "
          f"gap frames {W.CONTEXT}..{W.CONTEXT + a.length - 1}, target {W.CONTEXT + a.length}")
    print(f"{'':28s}" + " ".join(f"{t:6d}" for t in frames))
    bench_mean, bench_std = torch.tensor(z["bench_mean"]), torch.tensor(z["bench_std"])
    for name, (q, h) in methods:
        _, gp = B.tfk_quat(q, h, win.parents, win.offsets)
        for j in a.joints:
            for c in a.coords:
                row = gp[0, frames, B.JOINTS.index(j), "xyz".index(c)]
                print(f"{name[:18]:18s} {j:>7s} {c} " + " ".join(f"{float(v):6.2f}" for v in row))
    for name, (q, h) in methods[1:]:
        acc = E.Accumulator()
        E.measure(win, q, h, bench_mean, bench_std, acc)
        print(f"L2P {name}: {acc.result()['L2P']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
