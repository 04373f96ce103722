#!/usr/bin/python3
"""The slope of a training run's validation curve, and what it says about training longer.

  /usr/bin/python3 tools/train/learning_curve.py build/train/ckpt2/full_all.pt --now 0.514 --target 0.25

For each checkpoint (train.py's NAME.pt, whose log holds every validation), fits a power law
error = c * windows^slope by least squares in log-log space to the validation L2P ratio (the mean over
the validated lengths) from --min-windows on. With --now R --target G it also prints how many times the
checkpoint's windows the fit needs to bring a ratio R down to G: (R / G)^(-1 / slope). The fit includes
the cosine schedule's final descent, so it flatters the trend.
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train as TR  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--min-windows", type=int, default=100000)
    ap.add_argument("--max-windows", type=int, help="fit only the validations up to this count (the curve as it was then)")
    ap.add_argument("--now", type=float, help="a ratio the run has reached (for example its test L2P of SLERP's)")
    ap.add_argument("--target", type=float, help="the ratio to reach")
    a = ap.parse_args()
    for path in a.checkpoints:
        ck = TR.load_checkpoint(path)
        pts = [(e["windows"], np.mean([v["l2p_ratio"] for v in e["validation"].values()]))
               for e in ck["log"] if "validation" in e and e["windows"] >= a.min_windows
               and (a.max_windows is None or e["windows"] <= a.max_windows)]
        windows = ck["windows"] if a.max_windows is None else min(ck["windows"], a.max_windows)
        out = {"checkpoint": path, "windows": windows, "points": len(pts)}
        if len(pts) >= 2:
            slope = float(np.polyfit(np.log([p[0] for p in pts]), np.log([p[1] for p in pts]), 1)[0])
            out.update(slope=round(slope, 3), last_l2p_ratio=round(float(pts[-1][1]), 3))
            if a.now and a.target and slope < 0:
                k = (a.now / a.target) ** (-1.0 / slope)
                out.update(windows_factor=round(k, 1), windows_needed=int(round(k * windows, -5)))
        print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
