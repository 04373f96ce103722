#!/usr/bin/python3
"""A training checkpoint small enough to commit: train.py's NAME.pt with Adam's moments stored as
bfloat16 (fp32's range, so the second moments cannot underflow to 0; torch casts them back to the
parameters' float32 when train.py loads the optimizer state). Everything else (model weights in
float32, schedule, RNG states, windows seen, loss log) is kept as it is, so `train.py --checkpoint
DIR` resumes from the compact file exactly as from the full one, up to the moments' rounding.

  /usr/bin/python3 tools/train/compact_checkpoint.py build/train/ckpt/context.pt tools/train/checkpoints/context.pt
"""
import os
import sys

import torch


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    src, dst = sys.argv[1], sys.argv[2]
    try:
        ck = torch.load(src, map_location="cpu", weights_only=False)
    except TypeError:
        ck = torch.load(src, map_location="cpu")
    for state in ck["optimizer"]["state"].values():
        for k in ("exp_avg", "exp_avg_sq"):
            if k in state and state[k].is_floating_point():
                state[k] = state[k].to(torch.bfloat16)
    os.makedirs(os.path.dirname(dst) or ".", exist_ok=True)
    tmp = dst + ".partial"
    torch.save(ck, tmp)
    os.replace(tmp, dst)
    print(f"{dst}: {os.path.getsize(dst) / 2**20:.1f} MiB, {ck['windows']} windows seen")
    return 0


if __name__ == "__main__":
    sys.exit(main())
