#!/usr/bin/python3
"""Evaluates transition networks and two baselines on both parts of the Bandai test split.

  /usr/bin/python3 tools/train/evaluate.py build/train/ckpt/full.pt build/train/ckpt/context.pt build/train/ckpt/layer.pt
  (models: training checkpoints .pt or weights .safetensors with the trainer's "state_layout" metadata;
   none: the baselines only)

Writes build/train/eval.json and build/train/eval.md (a table in the form of the paper's Table 3 per
test part, then NPSS, foot skating and the middle-gap error).

Benchmark windows (Qin et al. 2022 / Harvey et al. 2020 style): in every test take, windows of 81
frames (10 context + 70 + 1 target) starting at frames 0, 40, 80, ... (offset k = 40, Qin et al.'s
LAFAN1 benchmark offset; takes shorter than 81 frames give none); for a transition length n the
window's first 10 + n + 1 frames are used, so every length sees the same starts. All windows are used
(no subsampling; --max-windows N keeps N evenly spaced ones per part). A model trained on shorter
transitions only (train.py --max-transition) gets "-" for the lengths beyond its range.

Metrics over the n generated frames, as in Qin et al.'s benchmark code:
  L2P   global joint positions (21 joints, FK) in the "mean-centred" frame of the window (its mean Hips
        ground position at the origin, the last context frame facing +z), z-scored per joint and
        coordinate with the mean/std of the train takes' mean-centred windows of 50 frames every 20
        (pack.py); per frame the L2 norm of the 63-vector difference, averaged over frames and windows.
  L2Q   global quaternions (21 joints) in that frame, sign-continuous along the window; per frame the L2
        norm of the 84-vector difference, averaged.
  NPSS  on the same quaternion curves over the generated frames: per dimension the L1 distance of the
        normalised cumulative power spectra, weighted by the ground truth's power over all windows.
  Differences from Qin et al.: the skeleton is Bandai's 21 joints (joint_Root dropped), +z is forward,
  the windows have no extra frame after the target (no post-processing), and the z-score statistics come
  from this train split.
  Per axis: L2P's squared z-scored errors summed over joints per axis (x lateral, y up, z forward),
        averaged over frames and windows; the markdown gives each model's as a fraction of SLERP's,
        which shows what the model has not learned yet (the z-scores weigh the narrow axes most).
  Foot skating: over the generated frames where a Toes joint is below 0.05 m in this and the previous
  frame, the fraction where it moved more than 0.025 m horizontally; counts pooled over windows per foot,
  then averaged over both feet (the spec's measure, include/s2m/metrics/quality.hpp).
  Middle gap: per test take one window with its gap in the middle of the take (start (L - T) / 2), the
  plain mean global joint position error in meters over the gap (21 joints), for n = 15, 30, 45.

Baselines:
  slerp     per joint SLERP of the local rotations between the last context frame and the target, the
            Hips position linear (the network's placeholder)
  inertial  in-betweening has no destination clip, so the interpolation above is the destination and the
            context is the source: at the last context frame the two agree in value but not in velocity,
            and the velocity offset (per joint angular velocity of the last context step minus the
            interpolation's, and the same for the Hips velocity) is inertialised as
            include/s2m/blend/inertialization.hpp does (critically damped spring, half-life 0.1 s, offsets
            applied as q = exp(offset) * q_interp and p = p_interp + offset). The offset left at the target
            frame is removed linearly over the gap so that the target is met exactly.
"""
import argparse
import json
import math
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import torch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import model as M  # noqa: E402
import windows as W  # noqa: E402

LENGTHS = (5, 15, 30, 45, 60, 70)
MIDDLE_LENGTHS = (15, 30, 45)
OFFSET = 40
HALFLIFE = 0.1
PARTS = (("repeat", "repeat takes"), ("unseen", "unseen style"))


def load_model(path):
    """-> (name, model, mean, std, parameters)."""
    name = os.path.splitext(os.path.basename(path))[0]
    if path.endswith(".pt"):
        import train as TR
        ck = TR.load_checkpoint(path)
        m = TR.build_model(ck["arch"])
        m.load_state_dict(ck["model"])
        mean, std = ck["mean"], ck["std"]
        info = {"windows_seen": ck["windows"], "model": ck["arch"]["model"],
                "max_transition": TR.max_transition_of(ck["arch"])}
    else:
        try:
            m = M.load(path)
            _, meta = M.read_safetensors(path)
        except (OSError, ValueError) as e:
            raise SystemExit(f"evaluate: {e}") from None
        layout = json.loads(meta["state_layout"])
        mean, std = np.array(layout["mean"], np.float32), np.array(layout["std"], np.float32)
        info = dict(json.loads(meta.get("training", "{}")), max_transition=layout["transition_frames"][1])
    m.eval()
    return name, m, torch.tensor(np.asarray(mean)), torch.tensor(np.asarray(std)), sum(p.numel() for p in m.parameters()), info


class Ensemble(torch.nn.Module):
    """The mean of several networks' outputs on the same input (an output ensemble, not a weight average:
    averaging the weights of independently trained networks does not give a working network)."""

    def __init__(self, members):
        super().__init__()
        self.members = torch.nn.ModuleList(members)

    def forward(self, x):
        return sum(m(x) for m in self.members) / len(self.members)


def load_ensemble(path):
    """"A+B+C" -> load_model's tuple for the output ensemble of A, B and C, named ens(a+b+c) by their stems.
    The members must share the input normalisation (the same packed training set), which is checked."""
    parts = [load_model(p) for p in path.split("+")]
    for p, m in zip(path.split("+"), parts):
        if not (torch.equal(m[2], parts[0][2]) and torch.equal(m[3], parts[0][3])):
            raise SystemExit(f"evaluate: {p} normalises its input differently from {path.split('+')[0]}; an ensemble needs one")
    info = {"members": [m[5] for m in parts], "max_transition": min(m[5]["max_transition"] for m in parts)}
    name = "ens(" + "+".join(m[0] for m in parts) + ")"
    return name, Ensemble([m[1] for m in parts]).eval(), parts[0][2], parts[0][3], sum(m[4] for m in parts), info


def load_models(paths):
    """load_model for each path ("A+B": load_ensemble); a stem that repeats gets its folder's name in
    front (base/context_rot, mirror/context_rot), since the results are keyed by name and two models must
    not share one."""
    models = []
    for path in paths:
        m = load_ensemble(path) if "+" in path else load_model(path)
        if any(m[0] == other[0] for other in models):
            m = (f"{os.path.basename(os.path.dirname(os.path.abspath(path)))}/{m[0]}",) + m[1:]
        if any(m[0] == other[0] for other in models):
            raise SystemExit(f"evaluate: two models named {m[0]} ({path}); copy one under another name")
        models.append(m)
    return models


def inertial(win):
    """The inertialisation baseline (module docstring) in the canonical frame: (local quats, hips)."""
    n, dt = win.n, 1.0 / B.FPS
    a = W.CONTEXT - 1
    q, h = win.q, win.h
    pq, ph = win.pq, win.ph
    y = 2.0 * math.log(2.0) / (HALFLIFE + 1e-5)
    w_ctx = B.tquat_log(B.tquat_mul(q[:, a], B.tquat_conj(q[:, a - 1]))) / dt  # [B, J, 3]
    w_int = B.tquat_log(B.tquat_mul(pq[:, a + 1], B.tquat_conj(pq[:, a]))) / dt
    v_ctx = (h[:, a] - h[:, a - 1]) / dt
    v_int = (ph[:, a + 1] - ph[:, a]) / dt
    t = torch.arange(1, n + 1, dtype=h.dtype) * dt  # time after the last context frame
    t_end = (n + 1) * dt
    decay = t * torch.exp(-y * t) - (t_end * math.exp(-y * t_end)) * t / t_end  # x(t) / v0, with the residual removed
    rot_off = (w_ctx - w_int)[:, None] * decay[None, :, None, None]  # [B, n, J, 3]
    pos_off = (v_ctx - v_int)[:, None] * decay[None, :, None]
    sl = slice(W.CONTEXT, W.CONTEXT + n)
    oq = pq.clone()
    oh = ph.clone()
    oq[:, sl] = B.tquat_mul(B.tquat_exp(rot_off), pq[:, sl])
    oh[:, sl] = ph[:, sl] + pos_off
    return oq, oh


def state_to_quats(win, state):
    b, t = state.shape[:2]
    rot = B.t6d_to_matrix(state[..., W.ROT].reshape(b, t, W.NJ, 6))
    return B.tmatrix_to_quat(rot), state[..., W.ROOT]


class Accumulator:
    def __init__(self):
        self.l2p, self.l2q, self.count = 0.0, 0.0, 0
        self.sq_axis = np.zeros(3)  # squared z-scored position error per axis (x lateral, y up, z forward), summed
        self.npss_num, self.npss_den = 0.0, 0.0
        self.contact, self.slid = np.zeros(2), np.zeros(2)

    def result(self):
        ratio = [self.slid[i] / self.contact[i] if self.contact[i] else 0.0 for i in range(2)]
        c = max(self.count, 1)
        return {"L2P": self.l2p / c, "L2Q": self.l2q / c,
                "NPSS": self.npss_num / self.npss_den if self.npss_den else 0.0,
                "foot_skating": float(np.mean(ratio)), "windows": self.count,
                "L2P_sq_axis": [float(v) / c for v in self.sq_axis]}


def skating_counts(gp, t0, t1, acc):
    """gp [B, T, J, 3]: frames t0..t1-1 against their previous frames."""
    for side, j in enumerate((B.JOINTS.index("Toes_L"), B.JOINTS.index("Toes_R"))):
        a, b = gp[:, t0 - 1:t1 - 1, j], gp[:, t0:t1, j]
        contact = (a[..., 1] < 0.05) & (b[..., 1] < 0.05)
        moved = torch.hypot(b[..., 0] - a[..., 0], b[..., 2] - a[..., 2]) > 0.025
        acc.contact[side] += float(contact.sum())
        acc.slid[side] += float((contact & moved).sum())


def npss(gt, pred):
    """[W, n, D] -> (sum of power-weighted EMD, sum of weights), as Qin et al.'s get_npss_loss_batch."""
    gt, pred = gt.double().numpy(), pred.double().numpy()
    gp_ = np.square(np.real(np.fft.fft(gt, axis=1)))
    pp_ = np.square(np.real(np.fft.fft(pred, axis=1)))
    gtot, ptot = gp_.sum(1), pp_.sum(1)
    gtot_t = gtot[:, None].copy()
    gtot_t[gtot_t < 1e-8] = np.inf
    ptot_t = ptot[:, None].copy()
    ptot_t[ptot_t < 1e-8] = np.inf
    emd = np.abs(np.cumsum(pp_ / ptot_t, 1) - np.cumsum(gp_ / gtot_t, 1)).sum(1)  # [W, D]
    return float((emd * gtot).sum()), float(gtot.sum())


def measure(win, quats, hips, bench_mean, bench_std, acc):
    """Adds one batch of a method's windows (canonical local quats and hips) to acc."""
    n = win.n
    sl = slice(W.CONTEXT, W.CONTEXT + n)
    centre = win.h[:, :, [0, 2]].mean(1)  # the ground truth's mean Hips ground position
    shift = torch.zeros_like(win.h[:, 0])
    shift[:, 0], shift[:, 2] = centre[:, 0], centre[:, 1]
    gq_p, gp_p = B.tfk_quat(quats, hips, win.parents, win.offsets)
    gq_t, gp_t = win.gq, win.gp
    zp = (gp_p - shift[:, None, None] - bench_mean) / bench_std
    zt = (gp_t - shift[:, None, None] - bench_mean) / bench_std
    dz = zp[:, sl] - zt[:, sl]  # [B, n, J, 3]
    acc.l2p += float(dz.flatten(2).norm(dim=-1).mean(1).sum())
    acc.sq_axis += dz.square().sum(2).mean(1).sum(0).double().numpy()
    qp = B.remove_quat_discontinuities(gq_p, dim=1)
    qt = B.remove_quat_discontinuities(gq_t, dim=1)
    # the same hemisphere as the ground truth at the last context frame (known, so equal up to rounding)
    a = W.CONTEXT - 1
    qp = torch.where((qp[:, a:a + 1] * qt[:, a:a + 1]).sum(-1, keepdim=True) < 0, -qp, qp)
    acc.l2q += float((qp[:, sl] - qt[:, sl]).flatten(2).norm(dim=-1).mean(1).sum())
    a, b = npss(qt[:, sl].flatten(2), qp[:, sl].flatten(2))
    acc.npss_num += a
    acc.npss_den += b
    acc.count += quats.shape[0]
    skating_counts(gp_p, W.CONTEXT, W.CONTEXT + n, acc)


def methods_for(win, models):
    out = {"slerp": (win.pq, win.ph), "inertial": inertial(win)}
    for name, m, mean, std, _, info in models:
        if win.n > info["max_transition"]:  # trained on shorter transitions only: no entry ("-")
            continue
        x = torch.cat([(win.placeholder - mean) / std, win.x[..., -1:]], dim=-1)
        with torch.no_grad():
            st = m(x) * std + mean
        out[name] = state_to_quats(win, st)
    return out


def benchmark_starts(takes, max_windows=0):
    """The benchmark windows' first frames (module docstring); max_windows > 0 keeps that many evenly spaced."""
    t_full = W.CONTEXT + W.MAX_TRANSITION + 1
    starts = np.concatenate([np.arange(s, s + l - t_full + 1, OFFSET) for s, l in zip(takes.take_start, takes.take_len) if l >= t_full])
    if max_windows and len(starts) > max_windows:
        starts = starts[np.linspace(0, len(starts) - 1, max_windows).astype(int)]
    return starts


def window_batches(takes, starts, n, batch=128):
    """The windows starting at `starts` with n frames to generate, `batch` at a time, unnormalised
    (features mean 0, std 1: the models normalise their own input in methods_for)."""
    t = W.CONTEXT + n + 1
    mean0, std0 = torch.zeros(W.STATE), torch.ones(W.STATE)
    for i in range(0, len(starts), batch):
        q, h, c = takes.gather(starts[i:i + batch], t)
        yield W.Window(q, h, c, n, mean0, std0, takes.offsets, takes.skeleton["parents"])


def benchmark(takes, models, bench_mean, bench_std, max_windows, batch=128, starts=None, lengths=LENGTHS):
    """-> ({length: {method: metrics}}, windows) over benchmark_starts, or over `starts` where given."""
    starts = benchmark_starts(takes, max_windows) if starts is None else starts
    res = {}
    for n in lengths:
        accs = {}
        gt_acc = Accumulator()
        for win in window_batches(takes, starts, n, batch):
            skating_counts(win.gp, W.CONTEXT, W.CONTEXT + n, gt_acc)
            for name, (mq, mh) in methods_for(win, models).items():
                measure(win, mq, mh, bench_mean, bench_std, accs.setdefault(name, Accumulator()))
        res[str(n)] = {k: v.result() for k, v in accs.items()}
        res[str(n)]["ground_truth"] = {"foot_skating": gt_acc.result()["foot_skating"]}
    return res, len(starts)


def middle_gap(takes, models):
    res = {}
    for n in MIDDLE_LENGTHS:
        t = W.CONTEXT + n + 1
        starts = np.array([s + (l - t) // 2 for s, l in zip(takes.take_start, takes.take_len) if l >= t], np.int64)
        errs = {}
        for win in window_batches(takes, starts, n):
            sl = slice(W.CONTEXT, W.CONTEXT + n)
            for name, (mq, mh) in methods_for(win, models).items():
                _, gp = B.tfk_quat(mq, mh, win.parents, win.offsets)
                e = (gp[:, sl] - win.gp[:, sl]).norm(dim=-1).mean(dim=(1, 2))
                errs.setdefault(name, []).append(e)
        r = {k: float(torch.cat(v).mean()) for k, v in errs.items()}
        res[str(n)] = {k: {"m": v, "of_slerp": v / r["slerp"]} for k, v in r.items()}
        res[str(n)]["takes"] = int(len(starts))
    return res


def markdown(report):
    lines = []
    names = report["methods"]
    params = report["parameters"]
    for part, title in PARTS:
        r = report["parts"][part]
        lines.append(f"### Test, {title} ({r['takes']} takes, {r['windows']} windows per length)\n")
        lines.append("| Frames | Param | " + " | ".join(f"L2P {n}" for n in LENGTHS) + " | " +
                     " | ".join(f"L2Q {n}" for n in LENGTHS) + " | Mean |")
        lines.append("|---|---:|" + "---:|" * (2 * len(LENGTHS) + 1))
        def entry(m, n):  # None where the model was not trained on n frames
            return r["benchmark"][str(n)].get(m)

        def cell(m, n, key, fmt):
            e = entry(m, n)
            return format(e[key], fmt) if e else "-"

        for m in names:
            p = [(entry(m, n) or {}).get("L2P") for n in LENGTHS]
            q = [(entry(m, n) or {}).get("L2Q") for n in LENGTHS]
            pc = f"{params[m] / 1e6:.2f}M" if params.get(m) else "-"
            mean_ = f"{np.mean(p + q):.3f}" if None not in p + q else "-"
            lines.append(f"| {m} | {pc} | " + " | ".join("-" if v is None else f"{v:.3f}" for v in p + q) + f" | {mean_} |")
        lines.append("")
        lines.append("| NPSS / foot skating | " + " | ".join(f"NPSS {n}" for n in LENGTHS) + " | " +
                     " | ".join(f"skate {n}" for n in LENGTHS) + " |")
        lines.append("|---|" + "---:|" * (2 * len(LENGTHS)))
        for m in names + ["ground_truth"]:
            if m == "ground_truth":
                npss_ = ["-"] * len(LENGTHS)
            else:
                npss_ = [cell(m, n, "NPSS", ".4f") for n in LENGTHS]
            sk = [cell(m, n, "foot_skating", ".3f") for n in LENGTHS]
            lines.append(f"| {m} | " + " | ".join(npss_ + sk) + " |")
        lines.append("")
        lines.append("| middle gap, mean joint error (m) [of SLERP] | " + " | ".join(f"{n} frames" for n in MIDDLE_LENGTHS) + " |")
        lines.append("|---|" + "---:|" * len(MIDDLE_LENGTHS))
        for m in names:
            lines.append(f"| {m} | " + " | ".join(
                f"{r['middle_gap'][str(n)][m]['m']:.4f} [{r['middle_gap'][str(n)][m]['of_slerp']:.3f}]" for n in MIDDLE_LENGTHS) + " |")
        lines.append("")
        def of_slerp(m, n):
            e = entry(m, n)
            return f"{e['L2P'] / entry('slerp', n)['L2P']:.3f}" if e else "-"

        lines.append("L2P of SLERP's: " + ", ".join(
            f"{m}: " + " / ".join(of_slerp(m, n) for n in LENGTHS)
            for m in names if m != "slerp") + f" (at {', '.join(map(str, LENGTHS))} frames)\n")
        def axes(m, n):
            return r["benchmark"][str(n)][m]["L2P_sq_axis"]

        def ratios(num, den):
            return "/".join(f"{a / b:.2f}" for a, b in zip(num, den))

        lines.append("Where L2P's error lies: the squared z-scored position error per axis (x lateral, y up, z forward), "
                     "of SLERP's on the same axis, at " + ", ".join(map(str, MIDDLE_LENGTHS)) + " frames: " + "; ".join(
            f"{m}: " + ", ".join(ratios(axes(m, n), axes("slerp", n)) for n in MIDDLE_LENGTHS)
            for m in names if m != "slerp") + ". SLERP's own split x/y/z: " + ", ".join(
            ratios(axes("slerp", n), [sum(axes("slerp", n))] * 3) for n in MIDDLE_LENGTHS) + "\n")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="*", help="checkpoints (.pt) or weights (.safetensors); A+B+C: the mean of those "
                                              "networks' outputs (an ensemble, its parameters summed)")
    ap.add_argument("--test", default="build/train/bandai_test.npz")
    ap.add_argument("--out", default="build/train/eval.json")
    ap.add_argument("--md", help="Markdown output (default: --out with .md)")
    ap.add_argument("--max-windows", type=int, default=0, help="keep this many evenly spaced benchmark windows per part (0: all)")
    a = ap.parse_args()
    torch.set_num_threads(1)
    t0 = time.time()
    models = load_models(a.models)
    z = np.load(a.test, allow_pickle=False)
    bench_mean = torch.tensor(z["bench_mean"])
    bench_std = torch.tensor(z["bench_std"])
    report = {"methods": ["slerp", "inertial"] + [m[0] for m in models],
              "parameters": {m[0]: m[4] for m in models},
              "models": {m[0]: dict(path=p, **m[5]) for m, p in zip(models, a.models)},
              "offset": OFFSET, "lengths": list(LENGTHS), "parts": {}}
    for part, _ in PARTS:
        takes = W.Takes(z, parts={part})
        bench, nwin = benchmark(takes, models, bench_mean, bench_std, a.max_windows)
        report["parts"][part] = {"takes": len(takes.names), "windows": int(nwin), "benchmark": bench,
                                 "middle_gap": middle_gap(takes, models)}
    report["seconds"] = round(time.time() - t0, 1)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(report, f, indent=1)
    md = markdown(report)
    with open(a.md or os.path.splitext(a.out)[0] + ".md", "w") as f:
        f.write(md + "\n")
    print(md)
    print(json.dumps({"json": a.out, "seconds": report["seconds"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
