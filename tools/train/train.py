#!/usr/bin/python3
"""Trains the Progressive Mask Transformer (Story-to-Motion appendix A) and its ablations on the packed
Bandai train takes (tools/train/pack.py), resumably.

  /usr/bin/python3 tools/train/train.py --model full --windows 300000 --minutes 150 --checkpoint build/train/ckpt
  /usr/bin/python3 tools/train/train.py --model full --checkpoint build/train/ckpt --export-only   # weights + ONNX

Models (same size and windows; only the schedule of the attention mask differs):
  full     r = 3 passes of one network, pass i of r hides the central (1 - i/r) of the frames to
           generate (the first pass all of them), the step embedding tells the pass; loss on every pass
  context  the paper's "Context Transformer" row (Qin et al. 2022): one pass, every frame to generate
           hidden in every layer
  layer    "without progressive generation": one pass, layer l of L hides the central (1 - l/L)
  plain    a diagnosis baseline, not a row of the paper: one pass, nothing hidden (like the plain
           encoder the issue measured); at equal windows it learns as the Context Transformer does

Windows (tools/train/windows.py): 10 context frames, n frames to generate drawn uniformly from 5..70
(5..--max-transition) per batch (so a batch has one shape, T = n + 11 tokens), one target frame;
canonical frame; the frames to generate start as SLERP / linear interpolation; features normalised by
the train set's mean/std.
Each network predicts a residual over its pass's input, with the output layer initialised to zero:
before training it reproduces the interpolation exactly.

Losses (appendix A, all on the frames to generate; the velocity terms also on the step into the target
frame), in meters and 6D units:
  state     1.0 smooth-L1 rotations (6D) + 1.0 smooth-L1 root position + 0.1 L1 contacts
  position  1.0 smooth-L1 FK joint positions + 0.5 L1 of the joint velocity error (smoothness; Qin et
            al. 2022's code penalises the raw speed instead, which slows motion down)
  foot      0.25 L1 of the Foot/Toes velocities times the predicted contact (clamped to 0..1, no
            gradient into the contact, as Qin et al. 2022)
  smooth-L1 threshold 0.01 (1 cm, 0.01 in 6D). With r passes each pass's output gets the loss, weight
  proportional to its index + 1 (1/6, 2/6, 3/6 for r = 3): the paper has every iteration produce a whole
  motion that the next refines but gives no weights; the last pass is what is used, so it weighs most.
--loss-weight, --loss-beta and --squared (the mean squared error for rot, root or pos) change these
for probes (tools/train/README.md); a checkpoint records what differs from the defaults.
Adam (0.9, 0.999), learning rate 1e-3 after a linear warm-up over 16k windows, cosine decay to 1e-4
at --windows; gradient norm clipped to 1; no dropout.

Checkpoint DIR/NAME.pt (NAME = --name, default the model): model, optimizer, schedule, RNG states,
windows seen, loss log; written atomically every --save-minutes and at the end, together with
DIR/NAME.safetensors (model.save's tensors and metadata plus "state_layout", "training", "license").
On resume the architecture comes from the checkpoint.
"""
import argparse
import json
import math
import os
import sys
import time

_blas = None
for i, arg in enumerate(sys.argv):
    if arg == "--blas-threads" and i + 1 < len(sys.argv):
        _blas = sys.argv[i + 1]
    elif arg.startswith("--blas-threads="):
        _blas = arg.split("=", 1)[1]
os.environ["OPENBLAS_NUM_THREADS"] = _blas or os.environ.get("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import model as M  # noqa: E402
import windows as W  # noqa: E402

MODELS = {"full": dict(iterations=3, mask_schedule="iteration"),
          "context": dict(iterations=1, mask_schedule="iteration"),
          "layer": dict(iterations=1, mask_schedule="layer"),
          "plain": dict(iterations=1, mask_schedule="none")}
LOSS_WEIGHTS = dict(rot=1.0, root=1.0, contact=0.1, pos=1.0, smooth=0.5, foot=0.25)
BETA = 0.01
SQUARABLE = ("rot", "root", "pos")  # the terms --squared can make mean squared errors
BETA_Z = 0.1  # smooth-L1 threshold of the z-scored position term
POS_WEIGHT_Z = 0.45  # its weight: about 1 per meter for forward errors (std 0.45 m), more sideways and up
CONTACT_IDX = [B.JOINTS.index(n) for n in B.CONTACT_JOINTS]
LICENSE = ("Trained on the Bandai Namco Research Motion Dataset (Kobayashi et al. 2023), CC BY-NC 4.0: "
           "these weights are derived from it and carry the same license (non-commercial, attribution).")


def load_checkpoint(path):
    try:
        return torch.load(path, map_location="cpu", weights_only=False)
    except TypeError:  # a torch without weights_only
        return torch.load(path, map_location="cpu")


def max_transition_of(arch):
    """The longest transition a checkpoint's model was trained on (older checkpoints: the full range)."""
    return arch.get("max_transition", W.MAX_TRANSITION)


def build_model(arch):
    kind = MODELS[arch["model"]]
    m = M.ProgressiveMaskTransformer(W.STATE, d_model=arch["d_model"], heads=arch["heads"], layers=arch["layers"],
                                     ffn=arch["ffn"], max_tokens=W.MAX_TOKENS, iterations=kind["iterations"],
                                     kpe_hidden=arch["kpe_hidden"], mask_schedule=kind["mask_schedule"],
                                     dropout=arch.get("dropout", 0.0))
    with torch.no_grad():  # start exactly at the placeholder
        m.decoder[2].weight.zero_()
        m.decoder[2].bias.zero_()
    return m


def train_outputs(model, x, passes_trained, rng, first_pass_only=False):
    """The outputs that get the loss, as the list window_losses takes, and the pass weights.
    "all": every pass of one forward, weights pass_weights(r). "one": one pass k per batch, drawn with
    probability pass_weights(r)[k] (k = 0 while first_pass_only); passes before it run without
    gradient (as at inference), so a batch costs about (1 + k/3) passes' work instead of 3 and the
    network learns each pass from its own earlier output."""
    r = model.iterations
    if passes_trained == "all" or r == 1:
        return model(x, all_passes=True), pass_weights(r)
    k = 0 if first_pass_only else int(rng.choice(r, p=pass_weights(r)))
    generate = x[..., -1] > 0.5
    first = generate[:1]
    if bool((generate == first).all()):  # a batch has one gap: one row of distances and masks serves all
        generate = first
    kd = M.keyframe_distances(generate)
    masks = model.masks_for(generate, r)
    rel_index = model.rel_index(x.shape[1])
    cur = x
    with torch.no_grad():
        kp = model.kpe(kd)
        for it in range(k):
            cur = torch.cat([model.run_pass(cur, kp, masks, it, rel_index), x[..., -1:]], dim=-1)
    out = model.run_pass(cur, model.kpe(kd), masks, k, rel_index)
    return [out], [1.0]


def pass_weights(r):
    w = [i + 1.0 for i in range(r)]
    return [v / sum(w) for v in w]


def window_losses(win, outs, mean, std, weights=LOSS_WEIGHTS, pos_scale=None, pass_w=None, beta=BETA, squared=()):
    """outs: list of the passes' normalised outputs [B, T, S], pass_w their weights (default
    pass_weights) -> (total, dict of the last output's terms). pos_scale [J, 3]: the position term's
    errors are divided by it (None: meters). beta: the smooth-L1 threshold of the rotation, root and
    meter position terms. squared: the terms among rot, root and pos that take the mean squared error
    instead (pos with pos_scale: L2P's own squared measure)."""
    t = win.x.shape[1]
    sl = slice(W.CONTEXT, t - 1)
    gt = win.state
    gvel = win.gp[:, W.CONTEXT:] - win.gp[:, W.CONTEXT - 1:-1]
    total, terms = 0.0, {}
    for pw, out in zip(pass_w or pass_weights(len(outs)), outs):
        st = out * std + mean
        _, _, gp = win.positions_of_state(st)
        vel = gp[:, W.CONTEXT:] - gp[:, W.CONTEXT - 1:-1]
        c = st[:, W.CONTEXT:, W.CONTACT].detach().clamp(0, 1)
        terms = {
            "rot": regression_loss(st[:, sl, W.ROT], gt[:, sl, W.ROT], beta, "rot" in squared),
            "root": regression_loss(st[:, sl, W.ROOT], gt[:, sl, W.ROOT], beta, "root" in squared),
            "contact": F.l1_loss(st[:, sl, W.CONTACT], gt[:, sl, W.CONTACT]),
            "pos": (regression_loss(gp[:, sl], win.gp[:, sl], beta, "pos" in squared) if pos_scale is None else
                    regression_loss(gp[:, sl] / pos_scale, win.gp[:, sl] / pos_scale, BETA_Z, "pos" in squared)),
            "smooth": F.l1_loss(vel, gvel),
            "foot": (c[..., None] * vel[:, :, CONTACT_IDX]).abs().mean(),
        }
        total = total + pw * sum(weights[k] * v for k, v in terms.items())
    return total, {k: float(v) for k, v in terms.items()}


def regression_loss(pred, target, beta, squared):
    return F.mse_loss(pred, target) if squared else F.smooth_l1_loss(pred, target, beta=beta)


def lr_at(windows, horizon, peak=1e-3, warmup=16000, floor=0.1):
    if windows < warmup:
        return peak * (windows + 1) / warmup
    p = min(1.0, (windows - warmup) / max(1.0, horizon - warmup))
    return peak * (floor + (1 - floor) * 0.5 * (1 + math.cos(math.pi * p)))


def predict(model, win, mean, std, passes=None):
    """The network's last pass, de-normalised: [B, T, S]."""
    with torch.no_grad():
        out = model(win.x, passes=passes)
    return out * std + mean


class Validation:
    """Fixed windows from the validation takes for n = 15, 30, 45 up to max_transition (starts every 20
    frames, at most 128 per length): the mean global joint position error (m) over the gap, the model's and SLERP's, their
    ratio, and the ratio of the two's L2P (z-scored positions, evaluate.py)."""

    def __init__(self, takes, mean, std, bench_std, max_transition=W.MAX_TRANSITION, lengths=(15, 30, 45), per_length=128):
        self.sets = []
        for n in (n for n in lengths if n <= max_transition):
            t = W.CONTEXT + n + 1
            starts = np.concatenate([np.arange(s, s + l - t + 1, 20) for s, l in zip(takes.take_start, takes.take_len) if l >= t])
            starts = starts[np.linspace(0, len(starts) - 1, min(per_length, len(starts))).astype(int)]
            q, h, c = takes.gather(starts, t)
            self.sets.append((n, W.Window(q, h, c, n, mean, std, takes.offsets, takes.skeleton["parents"])))
        self.mean, self.std, self.bench_std = mean, std, bench_std

    def __call__(self, model):
        model.eval()
        res = {}
        for n, win in self.sets:
            st = predict(model, win, self.mean, self.std)
            _, _, gp = win.positions_of_state(st)
            sl = slice(W.CONTEXT, W.CONTEXT + n)
            err = (gp[:, sl] - win.gp[:, sl]).norm(dim=-1).mean().item()
            _, _, gq = win.positions_of_state(win.placeholder)
            base = (gq[:, sl] - win.gp[:, sl]).norm(dim=-1).mean().item()
            l2p = ((gp[:, sl] - win.gp[:, sl]) / self.bench_std).flatten(2).norm(dim=-1).mean().item()
            l2p_base = ((gq[:, sl] - win.gp[:, sl]) / self.bench_std).flatten(2).norm(dim=-1).mean().item()
            res[str(n)] = {"model_m": round(err, 4), "slerp_m": round(base, 4), "ratio": round(err / base, 3),
                           "l2p_ratio": round(l2p / l2p_base, 3)}
        model.train()
        return res


def atomic_save(obj, path):
    tmp = path + ".partial-train"
    torch.save(obj, tmp)
    os.replace(tmp, path)


def loss_config(arch):
    """The loss a checkpoint was trained with, its defaults filled in for checkpoints older than the options."""
    return {"weights": dict(arch.get("loss_weights", LOSS_WEIGHTS)), "squared": list(arch.get("squared", ())),
            "beta": arch.get("loss_beta", BETA), "pos_space": arch.get("pos_space", "meters")}


def export(model, ckpt, path_base, onnx=False, averaged=False):
    layout = W.state_layout(ckpt["mean"], ckpt["std"], ckpt["skeleton"], max_transition_of(ckpt["arch"]))
    training = {"model": ckpt["arch"]["model"], "passes_trained": ckpt["arch"].get("passes_trained", "all"),
                "windows_seen": ckpt["windows"], "steps": ckpt["steps"],
                "batch": ckpt["arch"]["batch"], "data": "Bandai train split (data README), packed by tools/train/pack.py",
                "parameters": sum(p.numel() for p in model.parameters()),
                # how it was trained, so two files with the same windows can be told apart
                "loss": loss_config(ckpt["arch"]),
                "schedule_windows": ckpt["schedule"]["horizon"]}
    if averaged:  # NAME_ema: the weight average, not the weights of the last step
        training["weights"] = f"exponential moving average over a horizon of {ckpt['arch']['ema_windows']:g} windows"
    if ckpt["arch"].get("mirror"):
        training["mirror"] = ckpt["arch"]["mirror"]
    tmp = path_base + ".safetensors.partial-train"
    M.save_with_metadata(model, tmp, {"state_layout": layout, "training": training, "license": LICENSE})
    os.replace(tmp, path_base + ".safetensors")
    out = [path_base + ".safetensors"]
    if onnx:
        passes = model.iterations
        M.export_onnx(model, path_base + ".onnx", passes=passes, dynamic_tokens=True)
        out.append(path_base + ".onnx")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", choices=sorted(MODELS), default="full")
    ap.add_argument("--d-model", type=int, default=128)
    ap.add_argument("--layers", type=int, default=4)
    ap.add_argument("--heads", type=int, default=8)
    ap.add_argument("--ffn", type=int, default=512)
    ap.add_argument("--kpe-hidden", type=int, default=512)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--lr", type=float, default=1e-3, help="peak learning rate")
    ap.add_argument("--warmup", type=int, default=16000, help="warm-up, in windows")
    ap.add_argument("--windows", type=int, default=300000, help="train until this many windows seen in total (across resumes); also the cosine schedule's end")
    ap.add_argument("--minutes", type=float, default=0, help="stop (and checkpoint) after this many minutes; 0: no limit")
    ap.add_argument("--checkpoint", default="build/train/ckpt", help="folder of NAME.pt / NAME.safetensors")
    ap.add_argument("--name", help="checkpoint name (default: the model)")
    ap.add_argument("--data", default="build/train/bandai_train.npz")
    ap.add_argument("--device", default="cpu", choices=["cpu", "cuda"])
    ap.add_argument("--blas-threads", default=None, help="OpenBLAS threads (default 1; torch itself always uses one thread on CPU)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save-minutes", type=float, default=10)
    ap.add_argument("--log-seconds", type=float, default=60)
    ap.add_argument("--pos-space", choices=["bench", "meters"], default="meters",
                    help="the FK position term in meters (default), or z-scored per joint and coordinate by L2P's statistics "
                         "(bench, weight 0.45 times --loss-weight pos, threshold 0.1; at 50k windows of the context model no better in L2P's mean and "
                         "worse in L2Q, NPSS, skating and meters)")
    ap.add_argument("--squared", action="append", default=[], choices=SQUARABLE,
                    help="this term (repeatable) takes the mean squared error instead of appendix A's smooth L1")
    ap.add_argument("--passes-trained", choices=["one", "all"], default="all",
                    help="with r > 1 passes: all r passes of every batch, end to end, loss weights 1:2:3 (default; what "
                         "data/pmt.safetensors was trained with), or one pass per batch, drawn with those weights, the "
                         "passes before it without gradient (about 2x the windows per second, but pass 0 gets a sixth of "
                         "the batches and the model fell far behind per window)")
    ap.add_argument("--first-pass-windows", type=int, default=40000,
                    help="with --passes-trained one: train only the first pass (every frame to generate hidden) for this "
                         "many windows first (a curriculum: at 36k windows of 1:2:3 sampling from the start the network "
                         "was still at the interpolation's error, while the first pass alone leaves it after 10-20k)")
    ap.add_argument("--schedule-windows", type=int, default=0,
                    help="end the cosine schedule here instead of at --windows (a short probe on a long run's schedule: "
                         "its numbers at --windows compare with that run's log at the same count)")
    ap.add_argument("--loss-weight", action="append", default=[], metavar="TERM=W",
                    help=f"override one loss weight (terms {', '.join(LOSS_WEIGHTS)}; 0 drops the term); recorded in the checkpoint")
    ap.add_argument("--loss-beta", type=float, default=BETA, help=f"smooth-L1 threshold in meters and 6D units (default {BETA})")
    ap.add_argument("--max-transition", type=int, default=W.MAX_TRANSITION,
                    help=f"the longest transition trained (frames, {W.MIN_TRANSITION + 10}..{W.MAX_TRANSITION}; default "
                         f"{W.MAX_TRANSITION}): shorter only to reproduce the issue's reference encoder (45, T = 56); "
                         "the network keeps the 81-token tables, and the weights' metadata records the range")
    ap.add_argument("--mirror", type=float, default=None, metavar="P",
                    help="left/right mirroring: each training window is mirrored with probability P (windows.Mirror; "
                         "default: as the checkpoint, 0 for a new run); recorded in the checkpoint, and a resumed run may "
                         "change it (its log notes where)")
    ap.add_argument("--time-warp", type=float, default=None, metavar="P",
                    help="speed augmentation: each training batch is, with probability P, played faster or slower "
                         "(Takes.gather_at; speed log-uniform in [1/S, S], S = --time-warp-range); default: as the "
                         "checkpoint, 0 for a new run; recorded in the checkpoint, a resumed run may change it (its log notes where)")
    ap.add_argument("--time-warp-range", type=float, default=1.25, metavar="S",
                    help="the fastest speed of --time-warp (the slowest is 1/S; default 1.25)")
    ap.add_argument("--time-warp-vary", type=int, default=None, metavar="F",
                    help="with --time-warp: each window of a warped batch gets its own speed curve, the log-speed drawn "
                         "every F frames and linear in between (windows.speed_curves), instead of one speed per batch; "
                         "0: one speed (default: as the checkpoint, 0 for a new run; a resumed run may change it)")
    ap.add_argument("--dropout", type=float, default=None, metavar="P",
                    help="residual dropout in every layer, training only (default: as the checkpoint, 0 for a new run); "
                         "recorded in the checkpoint, a resumed run may change it (its log notes where)")
    ap.add_argument("--restart-schedule", action="store_true",
                    help="when resuming, start a new cosine schedule at the resumed window count: warm-up over --warmup "
                         "windows to --lr, down to a tenth of it at --schedule-windows (or --windows); noted in the log; pass it "
                         "once (a later resume with it restarts again)")
    ap.add_argument("--take-weight", action="append", default=[], metavar="PREFIX=W",
                    help="draw the windows of takes whose file name starts with PREFIX W times as often (e.g. "
                         "dataset-1=3; repeatable; default: as the checkpoint, uniform for a new run); recorded in the "
                         "checkpoint, a resumed run may change it (its log notes where); a take matching no prefix has weight 1")
    ap.add_argument("--ema-windows", type=float, default=None, metavar="H",
                    help="also keep an exponential moving average of the weights with a horizon of H windows (per step "
                         "decay exp(-batch / H)), validated at each save and written as NAME_ema.safetensors (default: as the "
                         "checkpoint, off for a new run; 0 turns it off); a resumed run may switch it on, the average starting "
                         "from the weights it resumes with")
    ap.add_argument("--change-loss", action="store_true",
                    help="when resuming, take the loss options (--loss-weight, --squared, --loss-beta, --pos-space) from this "
                         "command line instead of the checkpoint: a recipe change mid-schedule, noted in the log")
    ap.add_argument("--onnx", action="store_true", help="also write DIR/NAME.onnx at the end")
    ap.add_argument("--export-only", action="store_true", help="load the checkpoint, write the weights (+ ONNX), stop")
    a = ap.parse_args()
    torch.set_num_threads(1)
    dev = torch.device(a.device)
    name = a.name or a.model
    os.makedirs(a.checkpoint, exist_ok=True)
    ck_path = os.path.join(a.checkpoint, name + ".pt")
    base = os.path.join(a.checkpoint, name)

    arch = dict(model=a.model, d_model=a.d_model, layers=a.layers, heads=a.heads, ffn=a.ffn, kpe_hidden=a.kpe_hidden, batch=a.batch,
                pos_space=a.pos_space, passes_trained=a.passes_trained if MODELS[a.model]["iterations"] > 1 else "all")
    if not W.MIN_TRANSITION + 10 <= a.max_transition <= W.MAX_TRANSITION:
        ap.error(f"--max-transition must be in {W.MIN_TRANSITION + 10}..{W.MAX_TRANSITION}")
    if a.max_transition != W.MAX_TRANSITION:  # absent in older checkpoints: the full range
        arch["max_transition"] = a.max_transition
    loss_weights = dict(LOSS_WEIGHTS)
    for kv in a.loss_weight:
        k, _, v = kv.partition("=")
        if k not in LOSS_WEIGHTS or not v:
            ap.error(f"--loss-weight {kv}: expected TERM=W with TERM one of {', '.join(LOSS_WEIGHTS)}")
        loss_weights[k] = float(v)
    if loss_weights != LOSS_WEIGHTS:  # recorded only when changed, so older checkpoints resume as they are
        arch["loss_weights"] = loss_weights
    if a.loss_beta != BETA:
        arch["loss_beta"] = a.loss_beta
    if a.squared:
        arch["squared"] = sorted(set(a.squared))
    if arch["passes_trained"] == "one":
        arch["first_pass_windows"] = a.first_pass_windows
    ck = load_checkpoint(ck_path) if os.path.exists(ck_path) else None
    if ck:
        if ck["arch"] != arch:
            print(f"train: resuming {ck_path} with its architecture {ck['arch']} (command line: {arch})", file=sys.stderr)
        requested = arch
        arch = dict(ck["arch"])
        if a.change_loss:
            for key in ("loss_weights", "squared", "loss_beta", "pos_space"):
                arch.pop(key, None)
                if key in requested:
                    arch[key] = requested[key]
    if a.ema_windows is not None and a.ema_windows < 0:
        ap.error("--ema-windows H: H must be >= 0")
    if a.mirror is not None and not 0 <= a.mirror <= 1:
        ap.error("--mirror P: P must be in [0, 1]")
    if a.time_warp is not None and not 0 <= a.time_warp <= 1:
        ap.error("--time-warp P: P must be in [0, 1]")
    if a.time_warp_vary is not None and a.time_warp_vary < 0:
        ap.error("--time-warp-vary F: F must be >= 0 frames")
    if not a.time_warp_range >= 1:
        ap.error("--time-warp-range S: S must be >= 1")
    if a.dropout is not None and not 0 <= a.dropout < 1:
        ap.error("--dropout P: P must be in [0, 1)")
    if a.take_weight:
        tw = {}
        for item in a.take_weight:
            prefix, _, w = item.partition("=")
            try:
                tw[prefix] = float(w)
            except ValueError:
                ap.error(f"--take-weight {item}: expected PREFIX=W with a number W")
            if not prefix or not tw[prefix] > 0:
                ap.error(f"--take-weight {item}: expected a non-empty PREFIX and W > 0")
        arch.pop("take_weights", None)
        if any(w != 1.0 for w in tw.values()):
            arch["take_weights"] = tw
    # options a resumed run may change: key -> (the option, what arch records); 0 = off, absent from arch
    switches = {"ema_windows": (a.ema_windows, a.ema_windows), "mirror": (a.mirror, a.mirror),
                "dropout": (a.dropout, a.dropout), "time_warp": (a.time_warp, [a.time_warp, a.time_warp_range]),
                "time_warp_vary": (a.time_warp_vary, a.time_warp_vary)}
    for key, (value, recorded) in switches.items():
        if value is not None:
            arch.pop(key, None)
            if value > 0:
                arch[key] = recorded
    model = build_model(arch).to(dev)
    if a.export_only:
        if not ck:
            print(f"train: no checkpoint {ck_path}", file=sys.stderr)
            return 2
        m = build_model(arch)
        m.load_state_dict(ck["model"])
        written = export(m.eval(), ck, base, onnx=True)
        if ck.get("ema") is not None:
            m.load_state_dict(ck["ema"])
            written += export(m.eval(), ck, base + "_ema", onnx=True, averaged=True)
        print(json.dumps({"written": written, "windows_seen": ck["windows"]}))
        return 0

    z = np.load(a.data, allow_pickle=False)
    takes = W.Takes(z, dev, parts={"train"})
    val_takes = W.Takes(z, dev, parts={"val"})
    mean_np, std_np = z["feature_mean"], z["feature_std"]
    mean = torch.tensor(mean_np, device=dev)
    std = torch.tensor(std_np, device=dev)
    parents = takes.skeleton["parents"]
    loss = loss_config(arch)
    pos_space, weights, beta, squared = loss["pos_space"], loss["weights"], loss["beta"], tuple(loss["squared"])
    pos_scale = None
    if pos_space == "bench":
        pos_scale = torch.tensor(z["bench_std"], device=dev)
        weights["pos"] *= POS_WEIGHT_Z
    opt = torch.optim.Adam(model.parameters(), lr=a.lr, betas=(0.9, 0.999))
    rng = np.random.default_rng(a.seed)
    torch.manual_seed(a.seed)
    windows, steps, log = 0, 0, []
    sched = dict(peak=a.lr, warmup=a.warmup, horizon=a.schedule_windows or a.windows)
    if ck:
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["optimizer"])
        rng.bit_generator.state = ck["rng_numpy"]
        torch.set_rng_state(ck["rng_torch"])
        if dev.type == "cuda" and ck.get("rng_cuda") is not None:
            torch.cuda.set_rng_state(ck["rng_cuda"])
        windows, steps, log = ck["windows"], ck["steps"], ck["log"]
        if loss_config(arch) != loss_config(ck["arch"]):
            log.append({"windows": windows, "loss": loss_config(arch)})
        if arch.get("take_weights") != ck["arch"].get("take_weights"):
            log.append({"windows": windows, "take_weights": arch.get("take_weights", {})})
        for key in switches:
            if arch.get(key, 0.0) != ck["arch"].get(key, 0.0):
                log.append({"windows": windows, key: arch.get(key, 0.0)})
        sched = dict(ck["schedule"], horizon=a.schedule_windows or a.windows)
        if a.restart_schedule:  # a warm restart: the cosine again, from here
            sched = dict(peak=a.lr, warmup=a.warmup, start=windows, horizon=a.schedule_windows or a.windows)
            log.append({"windows": windows, "schedule": sched})
    ema, ema_decay = None, 0.0
    if arch.get("ema_windows", 0.0) > 0:
        ema_decay = math.exp(-a.batch / arch["ema_windows"])
        ema = build_model(arch).to(dev)
        if ck and ck.get("ema") is not None and ck["arch"].get("ema_windows", 0.0) > 0:
            ema.load_state_dict(ck["ema"])
        else:  # switched on here: the average starts from the weights trained so far
            ema.load_state_dict(model.state_dict())
        ema.eval()
    take_weight = None  # per training take, from arch["take_weights"] (the first matching prefix)
    if arch.get("take_weights"):
        take_weight = np.array([next((w for p, w in arch["take_weights"].items() if n.startswith(p)), 1.0)
                                for n in takes.names])
    mirror, mirror_p = None, arch.get("mirror", 0.0)
    if mirror_p > 0:
        sample = torch.arange(0, takes.frames, 20, device=dev)
        mirror = W.Mirror(takes.skeleton["names"], parents, takes.skeleton["offsets"], takes.quats[sample].cpu(),
                          takes.hips[sample].cpu(), B.CONTACT_JOINTS)
        # its own generator, so that the windows drawn are those of a run without mirroring (paired comparisons)
        mirror_rng = np.random.default_rng([a.seed, windows])
    warp_p, warp_s = arch.get("time_warp", [0.0, 1.0])
    warp_vary = arch.get("time_warp_vary", 0)
    warp_rng = np.random.default_rng([a.seed, windows, 1])  # its own generator, like the mirror's
    max_transition = max_transition_of(arch)
    validation = Validation(val_takes, mean, std, torch.tensor(z["bench_std"], device=dev), max_transition)
    nparams = sum(p.numel() for p in model.parameters())
    print(json.dumps({"model": arch, "parameters": nparams, "train_takes": len(takes.names), "train_frames": takes.frames,
                      "val_takes": len(val_takes.names), "windows_seen": windows, "target_windows": a.windows,
                      "device": str(dev), "openblas_threads": os.environ["OPENBLAS_NUM_THREADS"]}), flush=True)

    def checkpoint():
        ck_new = dict(arch=arch, model=model.state_dict(), optimizer=opt.state_dict(), schedule=sched,
                      rng_numpy=rng.bit_generator.state, rng_torch=torch.get_rng_state(),
                      rng_cuda=torch.cuda.get_rng_state() if dev.type == "cuda" else None,
                      windows=windows, steps=steps, log=log, mean=mean_np, std=std_np, skeleton=takes.skeleton,
                      ema=None if ema is None else {k: v.detach().cpu() for k, v in ema.state_dict().items()})
        atomic_save(ck_new, ck_path)
        export(cpu_copy(), ck_new, base)
        if ema is not None:
            export(cpu_copy(ema), ck_new, base + "_ema", averaged=True)
        return ck_new

    def cpu_copy(net=None):
        m = build_model(arch)
        m.load_state_dict({k: v.detach().cpu() for k, v in (model if net is None else net).state_dict().items()})
        return m.eval()

    def validate():
        log.append({"windows": windows, "validation": validation(model)})
        print(json.dumps(log[-1]), flush=True)
        if ema is not None:
            log.append({"windows": windows, "validation_ema": validation(ema)})
            print(json.dumps(log[-1]), flush=True)

    t_start = time.time()
    t_log, t_save = t_start, t_start
    acc, acc_n, w_log = {}, 0, windows
    model.train()
    stop_reason = "windows"
    while windows < a.windows:
        if a.minutes and time.time() - t_start > a.minutes * 60:
            stop_reason = "minutes"
            break
        n = int(rng.integers(W.MIN_TRANSITION, max_transition + 1))
        t = W.CONTEXT + n + 1
        if warp_p > 0 and warp_rng.random() < warp_p:
            if warp_vary > 0:
                pos = W.speed_curves(a.batch, t, warp_s, warp_vary, warp_rng)
            else:
                pos = np.arange(t, dtype=np.float64) * math.exp(warp_rng.uniform(-math.log(warp_s), math.log(warp_s)))
            starts = takes.sample_starts(W.span_of(pos), a.batch, rng, take_weight)
            q, h, c = takes.gather_at(starts, pos)
        else:
            starts = takes.sample_starts(t, a.batch, rng, take_weight)
            q, h, c = takes.gather(starts, t)
        if mirror is not None:
            flip = torch.as_tensor(mirror_rng.random(a.batch) < mirror_p, device=dev)
            if bool(flip.any()):
                mq, mh, mc = mirror(q[flip], h[flip], c[flip])
                q, h, c = q.clone(), h.clone(), c.clone()
                q[flip], h[flip], c[flip] = mq, mh, mc
        win = W.Window(q, h, c, n, mean, std, takes.offsets, parents)
        for g in opt.param_groups:
            g["lr"] = lr_at(windows - sched.get("start", 0), sched["horizon"] - sched.get("start", 0), sched["peak"], sched["warmup"])
        outs, pw = train_outputs(model, win.x, arch.get("passes_trained", "all"), rng,
                                 first_pass_only=windows < arch.get("first_pass_windows", 0))
        loss, terms = window_losses(win, outs, mean, std, weights, pos_scale, pw, beta, squared)
        with torch.no_grad():  # the placeholder's position term on the same batch: progress independent of n
            terms["pos_vs_slerp"] = terms["pos"] / max(window_losses(win, [win.x[..., :-1]], mean, std, weights, pos_scale, beta=beta, squared=squared)[1]["pos"], 1e-9)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        opt.step()
        if ema is not None:
            with torch.no_grad():
                for e, p in zip(ema.parameters(), model.parameters()):
                    e.mul_(ema_decay).add_(p, alpha=1.0 - ema_decay)
        windows += a.batch
        steps += 1
        terms["loss"] = float(loss)
        for k, v in terms.items():
            acc[k] = acc.get(k, 0.0) + v
        acc_n += 1
        now = time.time()
        if now - t_log >= a.log_seconds or windows >= a.windows:
            entry = {"windows": windows, "steps": steps, "lr": round(opt.param_groups[0]["lr"], 7),
                     "windows_per_s": round((windows - w_log) / (now - t_log), 1),
                     **{k: round(v / acc_n, 5) for k, v in acc.items()}}
            log.append(entry)
            print(json.dumps(entry), flush=True)
            acc, acc_n, t_log, w_log = {}, 0, now, windows
        if now - t_save >= a.save_minutes * 60:
            validate()
            checkpoint()
            t_save = time.time()
    validate()
    ck_new = checkpoint()
    if a.onnx:
        export(cpu_copy(), ck_new, base, onnx=True)
        if ema is not None:
            export(cpu_copy(ema), ck_new, base + "_ema", onnx=True, averaged=True)
    print(json.dumps({"stopped": stop_reason, "windows_seen": windows, "steps": steps, "checkpoint": ck_path,
                      "weights": base + ".safetensors", "seconds": round(time.time() - t_start, 1)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
