#!/usr/bin/python3
"""Where the L2P error of transition models lies, on one part of the test split: which joints, axes and
what share the Hips' height takes.

  /usr/bin/python3 tools/train/error_breakdown.py tools/train/checkpoints/full_all.pt --part repeat

The same benchmark windows as evaluate.py (every take, starts every 40 frames; --max-windows keeps
evenly spaced ones), the same z-scores (L2P's train-set std per joint and coordinate). For every
method and length it prints, as fractions of SLERP's on the same windows:
  total      the squared z-scored position error, summed over joints and axes (L2P squares to it,
             up to the mean over frames of the norms)
  x / y / z  the same per axis (x lateral, y up, z forward)
  hands x    the two Hand joints' lateral part (the part that the smooth-L1 models learn least)
  root       the part that the Hips' translation error moves every joint by, per axis
  no height  total with every joint shifted back by the Hips' height error (as if it were exact)
and, in millimetres, the Hips' height RMS error over the generated frames. The first line of each
length gives SLERP's own split of its squared error.
"""
import argparse
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy, as evaluate.py
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import evaluate as E  # noqa: E402
import windows as W  # noqa: E402


class Sums:
    def __init__(self):
        self.sq = 0.0        # [J, 3] squared z-error, mean over frames, summed over windows
        self.sq_root = 0.0   # [3] the Hips' translation error's part (every joint moved by it)
        self.sq_noheight = 0.0
        self.height = 0.0    # the Hips' squared height error (m^2), mean over frames, summed
        self.count = 0


def accumulate(win, quats, hips, std, acc):
    sl = slice(W.CONTEXT, W.CONTEXT + win.n)
    _, gp = B.tfk_quat(quats, hips, win.parents, win.offsets)
    d = (gp[:, sl] - win.gp[:, sl]) / std  # [B, n, J, 3]; the window's shift cancels
    dh = hips[:, sl] - win.h[:, sl]        # [B, n, 3] meters
    acc.sq = acc.sq + d.square().mean(1).sum(0).double()
    acc.sq_root = acc.sq_root + (dh[:, :, None] / std).square().sum(2).mean(1).sum(0).double()
    d[..., 1] -= dh[:, :, None, 1] / std[:, 1]
    acc.sq_noheight += float(d.square().sum((2, 3)).mean(1).sum())
    acc.height += float(dh[..., 1].square().mean(1).sum())
    acc.count += quats.shape[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="*", help="checkpoints (.pt) or weights (.safetensors)")
    ap.add_argument("--part", choices=[p for p, _ in E.PARTS], default="repeat")
    ap.add_argument("--test", default="build/train/bandai_test.npz")
    ap.add_argument("--lengths", type=int, nargs="*", default=[5, 15, 30, 45])
    ap.add_argument("--max-windows", type=int, default=0)
    a = ap.parse_args()
    torch.set_num_threads(1)
    models = E.load_models(a.models)
    z = np.load(a.test, allow_pickle=False)
    std = torch.tensor(z["bench_std"])
    takes = W.Takes(z, parts={a.part})
    starts = E.benchmark_starts(takes, a.max_windows)
    hands = [B.JOINTS.index("Hand_L"), B.JOINTS.index("Hand_R")]
    for n in a.lengths:
        sums = {}
        for win in E.window_batches(takes, starts, n):
            for name, (mq, mh) in E.methods_for(win, models).items():
                accumulate(win, mq, mh, std, sums.setdefault(name, Sums()))
        s = sums["slerp"]
        total = float(s.sq.sum())
        axis = s.sq.sum(0)
        print(f"{n} frames, {s.count} windows ({a.part}). SLERP's squared error: x {axis[0] / total:.2f}, "
              f"y {axis[1] / total:.2f}, z {axis[2] / total:.2f} of it; the hands' x {float(s.sq[hands, 0].sum()) / total:.2f}; "
              f"the Hips' height {1 - s.sq_noheight / total:.2f} ({1000 * np.sqrt(s.height / s.count):.1f} mm RMS)")
        for name, m in sums.items():
            if name == "slerp":
                continue
            ax = m.sq.sum(0)
            print(f"  {name:12s} total {float(m.sq.sum()) / total:.3f} | x/y/z " +
                  " ".join(f"{float(ax[k] / axis[k]):.2f}" for k in range(3)) +
                  f" | hands x {float(m.sq[hands, 0].sum() / s.sq[hands, 0].sum()):.2f}"
                  " | root x/y/z " + " ".join(f"{float(m.sq_root[k] / s.sq_root[k]):.2f}" for k in range(3)) +
                  f" | no height {m.sq_noheight / total:.3f} | Hips height {1000 * np.sqrt(m.height / m.count):.1f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
