#!/usr/bin/python3
"""The learned matching feature of Story-to-Motion section 3.2: a small auto-encoder over short
windows of the whole body's joint positions, whose code is the motion database's `learned` group.

Input of frame f of a take (include/s2m/features/pose_window_encoder.hpp computes exactly this):
for each offset o in OFFSETS, the global position of every joint of JOINTS at frame f + o (clamped to
the take), expressed in frame f's character frame (the Hips' ground projection at the origin, the
Hips' local +Z on the floor as +z), meters: len(OFFSETS) x 21 joints x 3 values. The window spans
+-8 frames (+-0.27 s at 30 fps): the pose, where each part is going and where it came from, so the
code carries the temporal cues and the style of the motion around f, not just one pose.

Network: input z-scored with the train set's mean/std (stored), encoder Linear-ReLU-Linear to a
CODE-value code, decoder Linear-ReLU-Linear back; mean squared reconstruction error on the z-scored
input. Only the encoder is written (safetensors: input_mean, input_std, encoder.0.*, encoder.2.*,
metadata "format", "offsets", "joints", "license", "training").

  /usr/bin/python3 tools/train/learned_feature.py --data build/train/bandai_train.npz --out data/learned_encoder.safetensors
  /usr/bin/python3 tools/train/learned_feature.py ... --fixture tests/data/learned_fixture.json   # parity fixture too

Trains on the train takes (data README split), reports the validation takes' reconstruction error.
"""
import argparse
import json
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402
from torch import nn  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import model as M  # noqa: E402
import windows as W  # noqa: E402

OFFSETS = [-8, -4, 0, 4, 8]
LICENSE = ("Trained on the Bandai Namco Research Motion Dataset (Kobayashi et al. 2023), CC BY-NC 4.0: "
           "these weights are derived from it and carry the same license (non-commercial, attribution).")


def take_inputs(quats, hips, parents, offsets):
    """One take: quats [N, J, 4] local, hips [N, 3] -> inputs [N, len(OFFSETS) * J * 3]."""
    gq, gp = B.tfk_quat(quats, hips, parents, offsets)  # [N, J, 4], [N, J, 3]
    n = quats.shape[0]
    facing = B.tfacing(gq[:, 0])  # [N, 2] (x, z)
    s, c = facing[:, 0], facing[:, 1]
    origin = torch.stack([hips[:, 0], torch.zeros_like(hips[:, 0]), hips[:, 2]], -1)
    parts = []
    for o in OFFSETS:
        idx = torch.clamp(torch.arange(n) + o, 0, n - 1)
        d = gp[idx] - origin[:, None]  # [N, J, 3]
        # character_frame::local_direction: x' = c x - s z, y' = y, z' = s x + c z
        x = c[:, None] * d[..., 0] - s[:, None] * d[..., 2]
        z = s[:, None] * d[..., 0] + c[:, None] * d[..., 2]
        parts.append(torch.stack([x, d[..., 1], z], -1))
    return torch.stack(parts, 1).reshape(n, -1)


def all_inputs(takes):
    out = []
    for s, l in zip(takes.take_start, takes.take_len):
        out.append(take_inputs(takes.quats[s:s + l], takes.hips[s:s + l], takes.skeleton["parents"], takes.offsets))
    return torch.cat(out)


class AutoEncoder(nn.Module):
    def __init__(self, inputs, hidden, code):
        super().__init__()
        self.encoder = nn.Sequential(nn.Linear(inputs, hidden), nn.ReLU(), nn.Linear(hidden, code))
        self.decoder = nn.Sequential(nn.Linear(code, hidden), nn.ReLU(), nn.Linear(hidden, inputs))

    def forward(self, x):
        return self.decoder(self.encoder(x))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="build/train/bandai_train.npz")
    ap.add_argument("--out", required=True, help="the encoder's .safetensors")
    ap.add_argument("--hidden", type=int, default=128)
    ap.add_argument("--code", type=int, default=16)
    ap.add_argument("--epochs", type=int, default=8)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--fixture", help="also write a parity fixture (JSON): one validation take's name, frames and codes")
    a = ap.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(a.seed)
    z = np.load(a.data, allow_pickle=False)
    train = W.Takes(z, "cpu", parts={"train"})
    val = W.Takes(z, "cpu", parts={"val"})
    t0 = time.time()
    with torch.no_grad():
        x_train, x_val = all_inputs(train), all_inputs(val)
    mean = x_train.mean(0)
    std = x_train.std(0).clamp(min=1e-2)
    zt, zv = (x_train - mean) / std, (x_val - mean) / std
    net = AutoEncoder(zt.shape[1], a.hidden, a.code)
    opt = torch.optim.Adam(net.parameters(), lr=a.lr)
    steps = a.epochs * ((len(zt) + a.batch - 1) // a.batch)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps, eta_min=a.lr * 0.05)
    g = torch.Generator().manual_seed(a.seed)
    log = []
    for epoch in range(a.epochs):
        perm = torch.randperm(len(zt), generator=g)
        total = 0.0
        for i in range(0, len(zt), a.batch):
            xb = zt[perm[i:i + a.batch]]
            loss = ((net(xb) - xb) ** 2).mean()
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss) * len(xb)
        with torch.no_grad():
            v = float(((net(zv) - zv) ** 2).mean())
            # the same error in meters: the mean joint position error of the reconstruction
            rec = net(zv) * std + mean
            m = float((rec - x_val).reshape(len(x_val), -1, 3).norm(dim=-1).mean())
        log.append({"epoch": epoch + 1, "train_mse": round(total / len(zt), 5), "val_mse": round(v, 5),
                    "val_joint_error_m": round(m, 4)})
        print(json.dumps(log[-1]), flush=True)
    training = {"train_takes": len(train.names), "train_frames": int(len(zt)), "val_takes": len(val.names),
                "epochs": a.epochs, "batch": a.batch, "lr": a.lr, "seconds": round(time.time() - t0, 1),
                "final": log[-1], "data": "Bandai train split (data README), packed by tools/train/pack.py",
                "made_by": "tools/train/learned_feature.py"}
    tensors = {"input_mean": mean, "input_std": std,
               "encoder.0.weight": net.encoder[0].weight, "encoder.0.bias": net.encoder[0].bias,
               "encoder.2.weight": net.encoder[2].weight, "encoder.2.bias": net.encoder[2].bias}
    meta = {"format": "s2m-pose-window-encoder-1", "offsets": json.dumps(OFFSETS), "joints": json.dumps(B.JOINTS),
            "license": LICENSE, "training": json.dumps(training, separators=(",", ":"))}
    tmp = a.out + ".partial"
    M.write_safetensors(tmp, tensors, meta)
    os.replace(tmp, a.out)
    print(json.dumps({"written": a.out, "parameters": sum(t.numel() for k, t in tensors.items() if k.startswith("encoder")),
                      **training}))
    if a.fixture:
        # a validation take (never trained on): frames spread over it, clamping at both ends included
        k = int(np.argmin(np.abs(val.take_len - 200)))
        s, l = int(val.take_start[k]), int(val.take_len[k])
        frames = sorted({0, 3, l // 3, l // 2, 2 * l // 3, l - 4, l - 1})
        with torch.no_grad():
            xi = take_inputs(val.quats[s:s + l], val.hips[s:s + l], val.skeleton["parents"], val.offsets)
            codes = net.encoder((xi - mean) / std)
        with open(a.fixture, "w") as f:
            json.dump({"take": val.names[k], "frames": frames,
                       "inputs": [[round(float(v), 6) for v in xi[i]] for i in frames[:2]],
                       "codes": [[round(float(v), 6) for v in codes[i]] for i in frames]}, f)
            f.write("\n")
        print(json.dumps({"fixture": a.fixture, "take": val.names[k], "frames": frames}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
