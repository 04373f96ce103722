#!/usr/bin/python3
"""The mean of several checkpoints' model weights (stochastic weight averaging over saved states of one
run): a checkpoint that evaluate.py reads and train.py --export-only writes out.

  /usr/bin/python3 tools/train/average_checkpoints.py A.pt B.pt C.pt --out DIR/NAME.pt

The output keeps the last input's everything else (architecture, windows seen, log, optimiser), so do
not resume training from it. The inputs must be one architecture.
"""
import argparse
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from train import load_checkpoint  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    cks = [load_checkpoint(p) for p in a.checkpoints]
    for p, ck in zip(a.checkpoints, cks):
        if ck["arch"]["model"] != cks[-1]["arch"]["model"] or ck["model"].keys() != cks[-1]["model"].keys():
            print(f"average_checkpoints: {p} is not the same architecture as {a.checkpoints[-1]}", file=sys.stderr)
            return 2
    out = dict(cks[-1])
    out["model"] = {k: (sum(ck["model"][k].double() for ck in cks) / len(cks)).to(v.dtype) for k, v in cks[-1]["model"].items()}
    out["averaged"] = [{"path": p, "windows": ck["windows"]} for p, ck in zip(a.checkpoints, cks)]
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    torch.save(out, a.out)
    print(f"average_checkpoints: {a.out}: the mean of {len(cks)} ({', '.join(str(ck['windows']) for ck in cks)} windows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
