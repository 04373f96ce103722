#!/usr/bin/python3
"""Training and evaluation windows for the transition network: the packed takes, the canonical frame,
the frame features, the interpolated placeholder, and the state layout written into the weights'
metadata (so that the C++ side builds exactly the same inputs).

A window is T = CONTEXT + n + 1 consecutive frames of one take: CONTEXT = 10 known context frames,
n frames to generate (5 <= n <= 70) and one known target frame. Per frame the state is

  [0, 126)    the 6D local rotation of each of the 21 joints (bandai.JOINTS order, 6 values each:
              the rotation matrix's first two columns [R00, R10, R20, R01, R11, R21]); the Hips'
              rotation is its world rotation expressed in the canonical frame
  [126, 129)  the Hips position in the canonical frame, meters (x, y, z; y is the height)
  [129, 133)  contacts Foot_L, Toes_L, Foot_R, Toes_R (0/1 from the data; the network predicts reals)

and the network's input is the normalised state (state - mean) / std followed by the generate flag
(1 for the n frames to generate, 0 for context and target). Canonical frame: the Hips' ground
projection at the last context frame (index CONTEXT - 1) is the origin, and the Hips' local +Z axis
projected on the floor there is +z (a rotation about +y only). The frames to generate start as the
placeholder: per joint the shorter-arc SLERP of the local quaternions of frames CONTEXT - 1 and T - 1
with weight k / (n + 1) for the k-th generated frame (k = 1..n), the Hips position linear with the
same weight, the contacts linear too.
"""
import math

import numpy as np
import torch

import bandai as B

CONTEXT = 10
MIN_TRANSITION = 5
MAX_TRANSITION = 70
MAX_TOKENS = CONTEXT + MAX_TRANSITION + 1  # 81
NJ = len(B.JOINTS)
ROT = slice(0, NJ * 6)
ROOT = slice(NJ * 6, NJ * 6 + 3)
CONTACT = slice(NJ * 6 + 3, NJ * 6 + 7)
STATE = NJ * 6 + 7  # 133
ROT_SCALE = 32767.0 / math.pi  # packed rotations: int16 of the scaled angle axis times this
STD_FLOOR = 1e-2  # a feature's std is at least this (a few 6D entries hardly vary)


# ----------------------------------------------------------------------------------------------
# packed takes

def encode_rotations(quats):
    return np.round(B.quat_log(quats) * ROT_SCALE).clip(-32767, 32767).astype(np.int16)


def decode_rotations(packed):
    return B.quat_exp(packed.astype(np.float64) / ROT_SCALE)


class Takes:
    """The takes of one packed file (a path, or the dict of arrays pack.py writes) on a device: quats
    [N, 21, 4], hips [N, 3], contacts [N, 4] as float32 tensors, take_start/take_len numpy arrays,
    names, parts and the skeleton. `parts`: keep only takes whose part is in it (train, val, repeat,
    unseen)."""

    def __init__(self, source, device="cpu", parts=None):
        z = np.load(source, allow_pickle=False) if isinstance(source, str) else source
        names = [str(s) for s in z["take_name"]]
        allparts = [str(p) for p in z["take_part"]]
        start, length = np.asarray(z["take_start"], np.int64), np.asarray(z["take_len"], np.int64)
        keep = np.array([parts is None or p in parts for p in allparts], bool)
        idx = np.concatenate([np.arange(s, s + l) for s, l, k in zip(start, length, keep) if k] or [np.zeros(0, np.int64)])
        self.names = [n for n, k in zip(names, keep) if k]
        self.part = [p for p, k in zip(allparts, keep) if k]
        self.take_len = length[keep]
        self.take_start = np.concatenate([[0], np.cumsum(self.take_len)[:-1]]).astype(np.int64)
        self.device = torch.device(device)
        self.quats = torch.tensor(decode_rotations(z["rot"][idx]), dtype=torch.float32, device=self.device)
        self.hips = torch.tensor(z["hips"][idx], dtype=torch.float32, device=self.device)
        bits = z["contacts"][idx]
        self.contacts = torch.tensor(np.stack([(bits >> i) & 1 for i in range(4)], -1), dtype=torch.float32, device=self.device)
        self.skeleton = dict(names=[str(s) for s in z["joint_names"]], parents=[int(p) for p in z["parents"]],
                             offsets=np.asarray(z["offsets"], np.float64))
        assert self.skeleton["names"] == B.JOINTS
        self.offsets = torch.tensor(self.skeleton["offsets"], dtype=torch.float32, device=self.device)
        self.frames = int(self.take_len.sum())
        self.arrays = z
        self._cum = {}

    def starts_for(self, t):
        """Every valid window start (global frame index) for windows of t frames."""
        return np.concatenate([np.arange(s, s + l - t + 1) for s, l in zip(self.take_start, self.take_len) if l >= t] or
                              [np.zeros(0, np.int64)])

    def sample_starts(self, t, count, rng, take_weight=None):
        """`count` window starts drawn uniformly over every valid (take, start) pair for t frames; with
        take_weight (one factor per take) a take's starts are drawn take_weight times as often."""
        if take_weight is not None:
            w = np.asarray(take_weight, np.float64)
            key = (t, w.tobytes())  # cached per length and weights
            if key not in self._cum:
                n = np.maximum(self.take_len - t + 1, 0)
                wn = n * w
                self._cum[key] = (np.cumsum(wn), wn, n)
            cum, wn, n = self._cum[key]
            r = rng.random(count) * cum[-1]
            take = np.minimum(np.searchsorted(cum, r, side="right"), len(n) - 1)
            # each start of a take spans w of the weighted line (w > 0); clamped against rounding
            off = np.floor((r - (cum[take] - wn[take])) / w[take]).astype(np.int64)
            return self.take_start[take] + np.clip(off, 0, n[take] - 1)
        if t not in self._cum:
            n = np.maximum(self.take_len - t + 1, 0)
            self._cum[t] = (np.cumsum(n), n)
        cum, n = self._cum[t]
        r = rng.integers(0, cum[-1], size=count)
        take = np.searchsorted(cum, r, side="right")
        return self.take_start[take] + (r - (cum[take] - n[take]))

    def gather(self, starts, t):
        idx = torch.as_tensor(np.asarray(starts)[:, None] + np.arange(t)[None], device=self.device)
        return self.quats[idx], self.hips[idx], self.contacts[idx]

    def gather_at(self, starts, pos):
        """Windows read at fractional frame offsets: frame k of window b is the take at starts[b] + pos[k]
        (pos [t], every window the same: np.arange(t) * speed plays them `speed` times as fast) or
        starts[b] + pos[b, k] (pos [B, t]); rotations normalised-lerped on the shorter arc between the two
        frames around it (at 30 fps nearly a SLERP), the Hips linear, the contacts from the nearer frame.
        The starts must leave span_of(pos) frames in their take (sample_starts(span_of(pos)) does)."""
        pos = np.asarray(pos, np.float64)
        i0 = np.floor(pos).astype(np.int64)
        f = torch.tensor(pos - i0, dtype=torch.float32, device=self.device)
        f = f[None, :, None] if f.ndim == 1 else f[:, :, None]
        idx0 = torch.as_tensor(np.asarray(starts)[:, None] + (i0[None] if i0.ndim == 1 else i0), device=self.device)
        q0, q1 = self.quats[idx0], self.quats[idx0 + 1]
        q1 = torch.where((q0 * q1).sum(-1, keepdim=True) < 0, -q1, q1)
        fq = f[..., None]
        q = q0 * (1 - fq) + q1 * fq
        q = q / q.norm(dim=-1, keepdim=True)
        h = self.hips[idx0] * (1 - f) + self.hips[idx0 + 1] * f
        c = torch.where(f < 0.5, self.contacts[idx0], self.contacts[idx0 + 1])
        return q, h, c


def span_of(pos):
    """Frames of a take that Takes.gather_at(starts, pos) reads from each start (the last frame's right
    neighbour included, which it always reads)."""
    return int(math.floor(np.max(pos))) + 2


def speed_curves(count, t, max_speed, every, rng):
    """[count, t] frame offsets for Takes.gather_at of windows whose speed varies along them: the log of
    the speed drawn uniformly in [-log S, log S] (S = max_speed) at frames 0, every, 2 every, ... and
    linear in between, the offsets its running sum from 0. A uniform warp keeps the timing inside a
    window; this one also moves a step or a swing earlier or later against its neighbours, so that a take
    seen once (dataset-1's one take per content and style) is seen with other timings."""
    knots = np.arange(0, t + every, every, dtype=np.float64)
    log_speed = rng.uniform(-math.log(max_speed), math.log(max_speed), size=(count, len(knots)))
    mid = np.arange(t - 1, dtype=np.float64) + 0.5  # step k -> k + 1 at the speed of its middle
    j = np.minimum((mid // every).astype(np.int64), len(knots) - 2)
    w = (mid - knots[j]) / every
    steps = np.exp(log_speed[:, j] * (1 - w) + log_speed[:, j + 1] * w)
    return np.concatenate([np.zeros((count, 1)), np.cumsum(steps, axis=1)], axis=1)


# ----------------------------------------------------------------------------------------------
# left/right mirroring (augmentation)

_REFLECTIONS = ((-1.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, -1.0), (-1.0, -1.0, -1.0))  # sign-diagonal, det -1


def mirror_partner(name):
    """Foot_L <-> Foot_R; a joint without a side is its own partner."""
    for a, b in (("_L", "_R"), ("_R", "_L")):
        if name.endswith(a):
            return name[:-len(a)] + b
    return name


class Mirror:
    """Left/right mirroring of world windows: the world reflected in its x = 0 plane (x is lateral once
    canonical() has turned a window to face +z, and canonical() commutes with the reflection), each joint's
    motion given to its partner (_L <-> _R), the contacts swapped the same way.

    A reflected rotation is no rotation, so each joint also gets a reflection on its local side: the mirrored
    global rotation of joint j's partner is M G_j N_j, with M the world reflection and N_j a sign-diagonal
    reflection. Then the mirrored local rotation is N_parent L_j N_j (N_parent = M for the root). N_j must map
    each child's partner offset onto the child's offset, so that FK of the mirrored pose is the mirror of the
    pose's FK; where the offsets leave N_j open (a leaf, or a bone along one axis: its twist) the data decides:
    the N that makes the mirrored local rotations of j closest, on average, to those of its partner. The
    construction checks both properties on the sample and raises if either fails."""

    def __init__(self, names, parents, offsets, sample_quats, sample_hips, contact_joints):
        offsets = np.asarray(offsets, np.float64)
        self.partner = [names.index(mirror_partner(n)) for n in names]
        if any(self.partner[self.partner[j]] != j for j in range(len(names))):
            raise ValueError("mirror: the _L/_R partners are not one to one")
        for j, p in enumerate(parents):
            pp = parents[self.partner[j]]
            if (p < 0) != (pp < 0) or (p >= 0 and self.partner[p] != pp):
                raise ValueError(f"mirror: {names[j]} and its partner {names[self.partner[j]]} have parents that are not partners")
        local = B.tquat_to_matrix(sample_quats.double())  # [F, J, 3, 3]
        world = torch.tensor(_REFLECTIONS[0], dtype=torch.float64)
        signs = [None] * len(names)
        for j, p in enumerate(parents):
            children = [c for c, pc in enumerate(parents) if pc == j]
            fits = []
            for cand in _REFLECTIONS:
                n = np.asarray(cand)
                err = max([np.abs(n * offsets[self.partner[c]] - offsets[c]).max() for c in children] or [0.0])
                fits.append(err)
            ok = [cand for cand, e in zip(_REFLECTIONS, fits) if e <= min(fits) + 1e-3]
            if min(fits) > 5e-3:
                raise ValueError(f"mirror: no reflection maps the child offsets of {names[j]} onto its partner's ({min(fits):.4f} m off)")
            left = world if p < 0 else signs[p]
            target = local[:, self.partner[j]].mean(0)
            best = min(ok, key=lambda cand: float(torch.linalg.norm(
                (left[:, None] * local[:, j] * torch.tensor(cand, dtype=torch.float64)[None, :]).mean(0) - target)))
            signs[j] = torch.tensor(best, dtype=torch.float64)
        # (D1 R D2)_ab = d1_a R_ab d2_b: one sign pattern per joint, indexed by the partner that receives it
        pattern = torch.stack([(world if p < 0 else signs[p])[:, None] * signs[j][None, :] for j, p in enumerate(parents)])
        self.pattern = pattern.float()
        self.order = torch.tensor(self.partner)  # new joint j <- old joint partner[j] (partners are an involution)
        self.contact_order = [contact_joints.index(mirror_partner(n)) for n in contact_joints]
        self.parents, self.offsets = list(parents), torch.tensor(offsets, dtype=torch.float32)
        self._check(sample_quats[:512].float(), sample_hips[:512].float())

    def __call__(self, quats, hips, contacts):
        """World quats [..., J, 4], hips [..., 3], contacts [..., C] -> their mirror."""
        pat = self.pattern.to(quats.device)
        mats = B.tquat_to_matrix(quats) * pat
        q = B.tmatrix_to_quat(mats)[..., self.order.to(quats.device), :]
        h = hips * hips.new_tensor([-1.0, 1.0, 1.0])
        return q, h, contacts[..., self.contact_order]

    def _check(self, quats, hips):
        c = torch.zeros(quats.shape[0], len(self.contact_order))
        q2, h2, _ = self(quats, hips, c)
        _, pos = B.tfk_quat(quats[None], hips[None], self.parents, self.offsets)
        _, pos2 = B.tfk_quat(q2[None], h2[None], self.parents, self.offsets)
        expect = pos[0][:, self.order] * torch.tensor([-1.0, 1.0, 1.0])
        err = float((pos2[0] - expect).abs().max())
        q3, h3, _ = self(q2, h2, c)
        back = float(torch.minimum((q3 - quats).abs().amax(-1), (q3 + quats).abs().amax(-1)).max())
        self.check = {"fk_error_m": err, "involution_error": back}
        if err > 2e-3 or back > 1e-3:  # float32 round trips through matrices
            raise ValueError(f"mirror: self-check failed (FK {err:.2e} m, mirror twice {back:.2e})")


# ----------------------------------------------------------------------------------------------
# windows

def canonical(quats, hips, frame=CONTEXT - 1):
    """World windows -> canonical ones (quats [B, T, J, 4] with the Hips' rotation re-expressed, hips
    [B, T, 3]); also the inverse yaw and the ground origin to undo it."""
    h, hq, inv, origin = B.tcanonical(hips, quats[:, :, 0], frame)
    q = torch.cat([hq[:, :, None], quats[:, :, 1:]], dim=2)
    return q, h, inv, origin


def to_world(quats, hips, inv, origin):
    """The inverse of canonical()."""
    yaw = B.tquat_conj(inv)[:, None]
    hq = B.tquat_mul(yaw.expand_as(quats[:, :, 0]), quats[:, :, 0])
    h = B.tquat_rotate(yaw.expand(hips.shape[:-1] + (4,)), hips) + origin[:, None]
    return torch.cat([hq[:, :, None], quats[:, :, 1:]], dim=2), h


def mean_centred(quats, hips, frame=CONTEXT - 1):
    """Qin et al. 2022 / Harvey et al. 2020 benchmark frame: the window's mean Hips ground position to the
    origin, then a rotation about +y so that frame `frame` faces +z."""
    origin = hips.mean(dim=1)
    origin[:, 1] = 0
    yaw = B.tyaw_quat(B.tfacing(quats[:, frame, 0]))
    inv = B.tquat_conj(yaw)[:, None]
    h = B.tquat_rotate(inv.expand(hips.shape[:-1] + (4,)), hips - origin[:, None])
    hq = B.tquat_mul(inv.expand_as(quats[:, :, 0]), quats[:, :, 0])
    return torch.cat([hq[:, :, None], quats[:, :, 1:]], dim=2), h


def benchmark_stats(takes, t=50, step=20):
    """Per (joint, coordinate) mean and std of the global positions in mean_centred() windows of t frames
    every `step` frames (Qin et al. 2022's "bench_stats": window 50, offset 20, on the training set)."""
    starts = np.concatenate([np.arange(s, s + l - t + 1, step) for s, l in zip(takes.take_start, takes.take_len) if l >= t])
    acc, acc2, count = torch.zeros(NJ, 3, dtype=torch.float64), torch.zeros(NJ, 3, dtype=torch.float64), 0
    for i in range(0, len(starts), 256):
        q, h, _ = takes.gather(starts[i:i + 256], t)
        q, h = mean_centred(q, h)
        _, p = B.tfk_quat(q, h, takes.skeleton["parents"], takes.offsets)
        p = p.reshape(-1, NJ, 3).double().cpu()
        acc += p.sum(0)
        acc2 += (p * p).sum(0)
        count += p.shape[0]
    mean = acc / count
    std = torch.sqrt(torch.clamp(acc2 / count - mean * mean, min=1e-12))
    return mean.float().numpy(), std.float().numpy(), len(starts)


def state_of(quats, hips, contacts):
    """[B, T, J, 4], [B, T, 3], [B, T, 4] -> [B, T, STATE]."""
    b, t = hips.shape[:2]
    return torch.cat([B.tquat_to_6d(quats).reshape(b, t, NJ * 6), hips, contacts], dim=-1)


def interpolate(quats, hips, contacts, n):
    """The placeholder: frames CONTEXT..CONTEXT+n-1 from frames CONTEXT-1 and CONTEXT+n (SLERP, linear,
    linear). Returns full windows with the gap filled."""
    a, b = CONTEXT - 1, CONTEXT + n
    w = torch.arange(1, n + 1, dtype=hips.dtype, device=hips.device) / (n + 1)  # [n]
    qa, qb = quats[:, a:a + 1], quats[:, b:b + 1]  # [B, 1, J, 4]
    qi = B.tquat_slerp(qa.expand(-1, n, -1, -1), qb.expand(-1, n, -1, -1), w[None, :, None, None])
    hi = hips[:, a:a + 1] + (hips[:, b:b + 1] - hips[:, a:a + 1]) * w[None, :, None]
    ci = contacts[:, a:a + 1] + (contacts[:, b:b + 1] - contacts[:, a:a + 1]) * w[None, :, None]
    q = torch.cat([quats[:, :CONTEXT], qi, quats[:, b:]], dim=1)
    h = torch.cat([hips[:, :CONTEXT], hi, hips[:, b:]], dim=1)
    c = torch.cat([contacts[:, :CONTEXT], ci, contacts[:, b:]], dim=1)
    return q, h, c


def generate_flags(b, t, device):
    g = torch.zeros(b, t, dtype=torch.bool, device=device)
    g[:, CONTEXT:t - 1] = True
    return g


class Window:
    """One batch of windows (all with n frames to generate), canonical, with its ground truth, its
    placeholder and the network's input."""

    def __init__(self, quats, hips, contacts, n, mean, std, offsets, parents):
        self.n = n
        b, t = hips.shape[:2]
        assert t == CONTEXT + n + 1
        self.q, self.h, self.inv, self.origin = canonical(quats, hips)
        self.c = contacts
        self.state = state_of(self.q, self.h, self.c)
        self.pq, self.ph, self.pc = interpolate(self.q, self.h, self.c, n)
        self.placeholder = state_of(self.pq, self.ph, self.pc)
        self.generate = generate_flags(b, t, hips.device)
        self.x = torch.cat([(self.placeholder - mean) / std, self.generate[..., None].to(hips.dtype)], dim=-1)
        self.offsets, self.parents = offsets, parents
        with torch.no_grad():
            self.gq, self.gp = B.tfk_quat(self.q, self.h, parents, offsets)  # canonical global

    def positions_of_state(self, state):
        """state [B, T, STATE] -> (local rotation matrices, global matrices, global positions)."""
        b, t = state.shape[:2]
        rot = B.t6d_to_matrix(state[..., ROT].reshape(b, t, NJ, 6))
        gr, gp = B.tfk_matrix(rot, state[..., ROOT], self.parents, self.offsets)
        return rot, gr, gp


def normalisation(takes, windows_per_take_step=20, t=MAX_TOKENS, seed=0):
    """Feature mean and std over canonical windows of t frames starting every `windows_per_take_step`
    frames of every take (contacts: mean 0, std 1, as Qin et al. 2022)."""
    starts = np.concatenate([np.arange(s, s + l - t + 1, windows_per_take_step) for s, l in zip(takes.take_start, takes.take_len) if l >= t])
    acc, acc2, count = torch.zeros(STATE, dtype=torch.float64), torch.zeros(STATE, dtype=torch.float64), 0
    for i in range(0, len(starts), 256):
        q, h, c = takes.gather(starts[i:i + 256], t)
        q, h, _, _ = canonical(q, h)
        s = state_of(q, h, c).reshape(-1, STATE).double().cpu()
        acc += s.sum(0)
        acc2 += (s * s).sum(0)
        count += s.shape[0]
    mean = acc / count
    std = torch.sqrt(torch.clamp(acc2 / count - mean * mean, min=0))
    mean[CONTACT], std[CONTACT] = 0.0, 1.0
    std = torch.clamp(std, min=STD_FLOOR)
    return mean.float().numpy(), std.float().numpy(), len(starts)


def state_layout(mean, std, skeleton, max_transition=MAX_TRANSITION):
    """The JSON "state_layout" metadata: everything needed to build the network's input and read its
    output without this code."""
    return {
        "version": 1,
        "fps": B.FPS,
        "context_frames": CONTEXT,
        "transition_frames": [MIN_TRANSITION, max_transition],
        "target_frames": 1,
        "window": "T = context_frames + n + 1 frames: context (known), n to generate, one target (known)",
        "joints": list(skeleton["names"]),
        "parents": list(skeleton["parents"]),
        "offsets_m": [[round(float(v), 6) for v in o] for o in skeleton["offsets"]],
        "skeleton_note": "Bandai joints from Hips on (joint_Root dropped: it never rotates); the Hips' "
                         "translation channel (plus joint_Root's, which is zero except in four short ds1 takes) in "
                         "meters is the root position; file centimeters * 0.01; BVH rotations ZXY (R = Rz Rx Ry)",
        "features": [
            {"name": "rotation_6d", "offset": ROT.start, "width": ROT.stop - ROT.start, "per_joint": 6,
             "layout": "each joint's local rotation matrix, first two columns: R00 R10 R20 R01 R11 R21; "
                       "the Hips (root) rotation is its world rotation in the canonical frame; decode by Gram-Schmidt"},
            {"name": "root_position", "offset": ROOT.start, "width": 3, "unit": "m",
             "layout": "Hips x y z in the canonical frame (y up, the height above the floor)"},
            {"name": "contacts", "offset": CONTACT.start, "width": 4, "joints": list(B.CONTACT_JOINTS),
             "rule": {"max_height_m": list(B.CONTACT_MAX_HEIGHT), "max_speed_m_s": B.CONTACT_MAX_SPEED,
                      "velocity": "backward difference, forward at frame 0, world frame"}},
        ],
        "state_width": STATE,
        "generate_flag_column": STATE,
        "canonical_frame": {"frame": CONTEXT - 1, "origin": "Hips ground projection (y = 0)",
                            "facing": "the Hips' local +Z axis projected on the floor becomes +z (rotation about +y only); "
                                      "if that projection is shorter than 1e-3, +z"},
        "placeholder": {"rotations": "per joint shorter-arc SLERP of the local quaternions of frames context_frames-1 "
                                     "and T-1, weight k/(n+1) for the k-th generated frame (k = 1..n)",
                        "root_position": "linear, same weights", "contacts": "linear, same weights"},
        "normalisation": "network input = (state - mean) / std for the state_width columns, then the generate flag "
                         "(1 = generate); the network's output is in the same normalised units",
        "mean": [float(v) for v in mean],
        "std": [float(v) for v in std],
    }
