#!/usr/bin/python3
"""L2P of transition models per group of takes: which takes the pooled number comes from.

  /usr/bin/python3 tools/train/group_breakdown.py build/train/ckpt_rot/full_rot_ema.safetensors --part repeat
  /usr/bin/python3 tools/train/group_breakdown.py MODEL --part train --group content --max-windows 4000

The windows are evaluate.py's benchmark windows (every take, starts every 40 frames), the metric its
L2P (z-scored global positions, the norm per frame averaged over frames and windows). For every group
and length it prints the group's windows, SLERP's L2P and each model's as a fraction of SLERP's on the
same windows, and the group's share of the model's summed error over the part (a group whose share is
much larger than its share of the windows is where the pooled ratio is lost).

Groups (--group): "archive" (dataset-1 or dataset-2, the file name's prefix), "content" (the file
name's content: dataset-1 ones prefixed ds1:, every dataset-2 take pooled as ds2), "content-style"
(dataset-1 per content and style, ds1:walk:proud, dataset-2 per content, ds2:walk), or "style".
A model argument A+B+C is the output ensemble of those networks (evaluate.py).
--part: repeat or unseen (the test split), val or train (bandai_train.npz: the held-out validation
takes, or the training takes themselves, to tell a generalisation gap from what a model never fits).
"""
import argparse
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy: one core, beside a training job
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import evaluate as E  # noqa: E402
import windows as W  # noqa: E402


def group_of(name, how):
    stem = os.path.splitext(os.path.basename(name))[0]  # dataset-N_{content}_{style}_{id}
    prefix, content, style = stem.split("_")[:3]
    archive = "ds1" if prefix == "dataset-1" else "ds2"
    if how == "archive":
        return archive
    if how == "content":
        return f"ds1:{content}" if archive == "ds1" else "ds2"
    if how == "content-style":  # dataset-1 per content and style (one test take each), dataset-2 per content
        return f"ds1:{content}:{style}" if archive == "ds1" else f"ds2:{content}"
    return style


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+", help="checkpoints (.pt) or weights (.safetensors); A+B: an output ensemble (evaluate.py)")
    ap.add_argument("--part", choices=["repeat", "unseen", "val", "train"], default="repeat")
    ap.add_argument("--group", choices=["archive", "content", "content-style", "style"], default="archive")
    ap.add_argument("--test", default="build/train/bandai_test.npz")
    ap.add_argument("--train", default="build/train/bandai_train.npz")
    ap.add_argument("--lengths", type=int, nargs="*", default=[15, 30, 45])
    ap.add_argument("--max-windows", type=int, default=0, help="keep this many evenly spaced windows (0: all)")
    a = ap.parse_args()
    torch.set_num_threads(1)
    models = E.load_models(a.models)
    z = np.load(a.train if a.part in ("val", "train") else a.test, allow_pickle=False)
    bench_mean, bench_std = torch.tensor(z["bench_mean"]), torch.tensor(z["bench_std"])
    takes = W.Takes(z, parts={a.part})
    starts = E.benchmark_starts(takes, a.max_windows)
    take_of = np.searchsorted(np.asarray(takes.take_start), starts, side="right") - 1
    labels = np.array([group_of(takes.names[t], a.group) for t in take_of])
    groups = sorted(set(labels), key=lambda g: (-int((labels == g).sum()), g))
    names = [m[0] for m in models]
    print(f"{a.part}: {len(takes.names)} takes, {len(starts)} windows; L2P, and each model's of SLERP's "
          f"(its share of the part's summed error)")
    lengths = a.lengths or E.LENGTHS
    per_group = {g: E.benchmark(takes, models, bench_mean, bench_std, 0, starts=starts[labels == g], lengths=lengths)[0]
                 for g in groups}

    def summed(n, m, g):  # -> (the summed per-window L2P, windows) of method m over group g (None: all)
        res = [per_group[g]] if g is not None else per_group.values()
        return sum(r[str(n)][m]["L2P"] * r[str(n)][m]["windows"] for r in res), sum(r[str(n)][m]["windows"] for r in res)

    for n in lengths:
        print(f"{n} frames")
        for label, g in [("all", None)] + [(g, g) for g in groups]:
            s, count = summed(n, "slerp", g)
            cells = []
            for m in names:
                v = summed(n, m, g)[0]
                cells.append(f"{m} {v / s:.3f} ({v / summed(n, m, None)[0]:.0%})")
            print(f"  {label:18s} {count:5d} windows ({count / len(starts):4.0%})  SLERP {s / count:.3f}  " + "  ".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
