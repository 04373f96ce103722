#!/usr/bin/python3
"""The Bandai Namco motion collection for training: BVH parsing, the train/test split, quaternion and
6D rotation helpers and forward kinematics (numpy and batched, differentiable torch).

Conventions (../shared/data/bandai/README.md): 22 joints with 6 channels (Xposition Yposition
Zposition Zrotation Xrotation Yrotation; R = Rz Rx Ry, degrees), centimeters, Y up, 30 fps.
joint_Root never rotates (and translates in only four short ds1 takes, which is added to
the Hips), so it is dropped: the model's skeleton is the 21 joints from Hips on, Hips
is the root, its translation channel is its world position and its rotation its world rotation.
The other joints' position channels equal their offsets (one skeleton for the collection), so the
offsets of the first take serve for all. Everything here is in meters.

Quaternions are (w, x, y, z) arrays, Hamilton product, q * v * q^-1 rotates v.
"""
import math
import os
import re

import numpy as np

CM = 0.01  # meters per file unit
FPS = 30
JOINTS = ["Hips", "Spine", "Chest", "Neck", "Head",
          "Shoulder_L", "UpperArm_L", "LowerArm_L", "Hand_L",
          "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",
          "UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L",
          "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"]
CONTACT_JOINTS = ["Foot_L", "Toes_L", "Foot_R", "Toes_R"]  # contact bit order (include/s2m/features/contacts.hpp)
CONTACT_MAX_HEIGHT = [0.15, 0.08, 0.15, 0.08]  # m above the floor
CONTACT_MAX_SPEED = 0.4  # m/s
FORWARD_AXIS = np.array([0.0, 0.0, 1.0])  # the Hips' local axis pointing where the character walks

_NAME = re.compile(r"dataset-(\d)_(.+)_(.+)_(\d+)\.bvh$")


# ----------------------------------------------------------------------------------------------
# split (data README: "The split every model and every score uses")

def parse_name(path):
    """'dataset-2_walk_active_010.bvh' -> (2, 'walk', 'active', 10)."""
    m = _NAME.search(os.path.basename(path))
    if not m:
        raise ValueError(f"{path}: not a Bandai take name (dataset-N_content_style_id.bvh)")
    return int(m.group(1)), m.group(2), m.group(3), int(m.group(4))


def is_test_unseen(path):
    """Every take in the style youthful (ds2) or musical (ds1), whatever its id."""
    _, _, style, _ = parse_name(path)
    return style in ("youthful", "musical")


def is_test_repeat(path):
    """ds2 takes whose id is a multiple of 10 and ds1 takes with id 002 (outside the unseen styles)."""
    ds, _, _, ident = parse_name(path)
    if is_test_unseen(path):
        return False
    return (ds == 2 and ident % 10 == 0) or (ds == 1 and ident == 2)


def is_train(path):
    """Everything else (validation is picked from these)."""
    return not is_test_unseen(path) and not is_test_repeat(path)


def is_validation(path):
    """The validation subset of train, by take: about 3% (a hash of the name, so stable)."""
    import zlib
    return is_train(path) and zlib.crc32(os.path.basename(path).encode()) % 33 == 0


def list_takes(raw_dir):
    """Every .bvh under raw_dir (the unpacked archives), sorted by file name."""
    out = []
    for root, _, files in os.walk(raw_dir):
        out += [os.path.join(root, f) for f in files if f.endswith(".bvh")]
    return sorted(out, key=os.path.basename)


# ----------------------------------------------------------------------------------------------
# BVH

def read_bvh(path):
    """-> dict(names, parents, offsets [J,3] file units, channels [J] lists, frames [F, C] float64,
    frame_time). Only what the Bandai files use (every joint with its channels, End Sites skipped)."""
    with open(path) as f:
        text = f.read()
    head, _, motion = text.partition("MOTION")
    names, parents, offsets, channels = [], [], [], []
    stack, end_site = [], False
    tokens = head.split()
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            names.append(tokens[i + 1])
            parents.append(stack[-1] if stack else -1)
            i += 2
            continue
        if t == "End":
            end_site = True
            i += 2
            continue
        if t == "{":
            stack.append(None if end_site else len(names) - 1)
            i += 1
            continue
        if t == "}":
            stack.pop()
            end_site = False
            i += 1
            continue
        if t == "OFFSET":
            if not end_site:
                offsets.append([float(v) for v in tokens[i + 1:i + 4]])
            i += 4
            continue
        if t == "CHANNELS":
            n = int(tokens[i + 1])
            channels.append(tokens[i + 2:i + 2 + n])
            i += 2 + n
            continue
        i += 1
    # parents refer to the stack entries (joint indices); End Site entries are None
    parents = [p if p is not None else -1 for p in parents]
    lines = motion.strip().split("\n")
    nframes = int(lines[0].split(":")[1])
    frame_time = float(lines[1].split(":")[1])
    data = np.array(" ".join(lines[2:]).split(), dtype=np.float64)
    width = sum(len(c) for c in channels)
    if data.size != nframes * width:
        raise ValueError(f"{path}: expected {nframes * width} values, found {data.size}")
    return dict(names=names, parents=parents, offsets=np.array(offsets), channels=channels,
                frames=data.reshape(nframes, width), frame_time=frame_time)


def euler_to_quat(angles_deg, order):
    """angles [..., 3] degrees in the order's axes (e.g. 'ZXY': R = Rz(a) Rx(b) Ry(c)) -> [..., 4]."""
    q = None
    for k, ax in enumerate(order):
        h = np.radians(angles_deg[..., k]) * 0.5
        e = np.zeros(angles_deg.shape[:-1] + (4,))
        e[..., 0] = np.cos(h)
        e[..., 1 + "XYZ".index(ax)] = np.sin(h)
        q = e if q is None else quat_mul(q, e)
    return q


def load_take(path, skeleton=None):
    """-> (hips_position [F,3] m, local quaternions [F,21,4], skeleton dict). The skeleton (joint names
    JOINTS, parents, offsets in m) comes from the file; when `skeleton` is given the file must match it
    within 1 mm."""
    b = read_bvh(path)
    idx = [b["names"].index(n) for n in JOINTS]
    if b["names"][0] != "joint_Root" or len(b["names"]) != 22:
        raise ValueError(f"{path}: not the Bandai skeleton")
    f = b["frames"]
    if np.abs(f[:, 3:6]).max() > 1e-6:
        raise ValueError(f"{path}: joint_Root rotates")
    parents = []
    for n in JOINTS:
        p = b["parents"][b["names"].index(n)]
        parents.append(-1 if b["names"][p] == "joint_Root" else JOINTS.index(b["names"][p]))
    offsets = b["offsets"][idx] * CM
    offsets[0] = 0.0  # the Hips' offset line is just its first frame's position
    sk = dict(names=list(JOINTS), parents=parents, offsets=offsets)
    if skeleton is not None:
        if skeleton["parents"] != parents or np.abs(skeleton["offsets"] - offsets).max() > 1e-3:
            raise ValueError(f"{path}: skeleton differs from the collection's")
    quats = np.empty((f.shape[0], len(JOINTS), 4))
    for k, j in enumerate(idx):
        ch = b["channels"][j]
        rot = [c for c in ch if c.endswith("rotation")]
        cols = [6 * j + ch.index(c) for c in rot]  # every joint has 6 channels in these files
        quats[:, k] = euler_to_quat(f[:, cols], "".join(c[0] for c in rot))
    hj = idx[0]
    ch = b["channels"][hj]
    hips = f[:, [6 * hj + ch.index(c) for c in ("Xposition", "Yposition", "Zposition")]] * CM
    # joint_Root is a fixed origin except in four short ds1 takes (20-31 frames) where it translates
    hips = hips + f[:, 0:3] * CM
    return hips, quats, sk


# ----------------------------------------------------------------------------------------------
# numpy quaternions

def quat_mul(a, b):
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def quat_conj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_rotate(q, v):
    qv = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    return quat_mul(quat_mul(q, qv), quat_conj(q))[..., 1:]


def quat_log(q):
    """Scaled angle axis (the shorter way round) [..., 3]."""
    q = np.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1, keepdims=True)
    ang = 2.0 * np.arctan2(s, q[..., :1])
    return np.where(s > 1e-10, v * ang / np.maximum(s, 1e-12), 2.0 * v)


def quat_exp(r):
    a = np.linalg.norm(r, axis=-1, keepdims=True)
    h = a * 0.5
    s = np.where(a > 1e-10, np.sin(h) / np.maximum(a, 1e-12), 0.5)
    return np.concatenate([np.cos(h), r * s], axis=-1)


def quat_to_matrix(q):
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def fk_numpy(quats, hips, skeleton):
    """local quaternions [..., J, 4], hips position [..., 3] -> (global quats [..., J, 4], positions [..., J, 3])."""
    par, off = skeleton["parents"], skeleton["offsets"]
    gq = [None] * len(par)
    gp = [None] * len(par)
    for j, p in enumerate(par):
        if p < 0:
            gq[j], gp[j] = quats[..., j, :], hips
        else:
            gq[j] = quat_mul(gq[p], quats[..., j, :])
            gp[j] = gp[p] + quat_rotate(gq[p], np.broadcast_to(off[j], hips.shape))
    return np.stack(gq, -2), np.stack(gp, -2)


def contacts_numpy(positions, frame_time=1.0 / FPS, skeleton=None):
    """positions [F, J, 3] world (m) -> [F, 4] uint8: Foot_L, Toes_L, Foot_R, Toes_R touch the floor
    when lower than 15 / 8 cm and slower than 0.4 m/s; velocity by backward difference (forward at
    frame 0), as include/s2m/features/contacts.hpp."""
    idx = [JOINTS.index(n) for n in CONTACT_JOINTS]
    p = positions[:, idx]
    v = np.empty_like(p)
    if len(p) < 2:
        v[:] = 0
    else:
        v[1:] = (p[1:] - p[:-1]) / frame_time
        v[0] = v[1]
    low = p[..., 1] < np.array(CONTACT_MAX_HEIGHT)
    slow = np.linalg.norm(v, axis=-1) < CONTACT_MAX_SPEED
    return (low & slow).astype(np.uint8)


# ----------------------------------------------------------------------------------------------
# torch: rotations, 6D, FK (batched, differentiable)

def _torch():
    import torch
    return torch


def tquat_mul(a, b):
    torch = _torch()
    aw, ax, ay, az = a.unbind(-1)
    bw, bx, by, bz = b.unbind(-1)
    return torch.stack([aw * bw - ax * bx - ay * by - az * bz,
                        aw * bx + ax * bw + ay * bz - az * by,
                        aw * by - ax * bz + ay * bw + az * bx,
                        aw * bz + ax * by - ay * bx + az * bw], dim=-1)


def tquat_conj(q):
    return q * q.new_tensor([1.0, -1.0, -1.0, -1.0])


def tquat_rotate(q, v):
    torch = _torch()
    qv = torch.cat([torch.zeros_like(v[..., :1]), v], dim=-1)
    return tquat_mul(tquat_mul(q, qv), tquat_conj(q))[..., 1:]


def tquat_to_matrix(q):
    torch = _torch()
    w, x, y, z = q.unbind(-1)
    return torch.stack([
        torch.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        torch.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        torch.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def tmatrix_to_quat(m):
    """[..., 3, 3] rotation matrices -> [..., 4] unit quaternions (w >= 0), branch-free (Shepperd)."""
    torch = _torch()
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    w = torch.sqrt(torch.clamp(1 + m00 + m11 + m22, min=0)) * 0.5
    x = torch.sqrt(torch.clamp(1 + m00 - m11 - m22, min=0)) * 0.5
    y = torch.sqrt(torch.clamp(1 - m00 + m11 - m22, min=0)) * 0.5
    z = torch.sqrt(torch.clamp(1 - m00 - m11 + m22, min=0)) * 0.5
    x = torch.copysign(x, m[..., 2, 1] - m[..., 1, 2])
    y = torch.copysign(y, m[..., 0, 2] - m[..., 2, 0])
    z = torch.copysign(z, m[..., 1, 0] - m[..., 0, 1])
    q = torch.stack([w, x, y, z], -1)
    return q / torch.linalg.norm(q, dim=-1, keepdim=True).clamp(min=1e-12)


def tquat_to_6d(q):
    """[..., 4] -> [..., 6]: the matrix's first two columns [R00, R10, R20, R01, R11, R21]
    (include/s2m/core/rotation6d.hpp)."""
    m = tquat_to_matrix(q)
    return m[..., :, :2].transpose(-1, -2).reshape(q.shape[:-1] + (6,))


def t6d_to_matrix(r):
    """[..., 6] -> [..., 3, 3] by Gram-Schmidt (columns b1, b2, b1 x b2), as rotation6d.hpp."""
    torch = _torch()
    a1, a2 = r[..., :3], r[..., 3:]
    b1 = a1 / torch.linalg.norm(a1, dim=-1, keepdim=True).clamp(min=1e-8)
    b2 = a2 - (b1 * a2).sum(-1, keepdim=True) * b1
    b2 = b2 / torch.linalg.norm(b2, dim=-1, keepdim=True).clamp(min=1e-8)
    b3 = torch.cross(b1, b2, dim=-1)
    return torch.stack([b1, b2, b3], dim=-1)


def tquat_slerp(a, b, t):
    """a, b [..., 4], t broadcastable to [..., 1]: the shorter arc."""
    torch = _torch()
    d = (a * b).sum(-1, keepdim=True)
    b = torch.where(d < 0, -b, b)
    d = d.abs().clamp(max=1.0)
    theta = torch.acos(d)
    s = torch.sin(theta)
    small = s < 1e-6
    wa = torch.where(small, 1 - t, torch.sin((1 - t) * theta) / torch.where(small, torch.ones_like(s), s))
    wb = torch.where(small, t, torch.sin(t * theta) / torch.where(small, torch.ones_like(s), s))
    q = wa * a + wb * b
    return q / torch.linalg.norm(q, dim=-1, keepdim=True)


def tquat_log(q):
    torch = _torch()
    q = torch.where(q[..., :1] < 0, -q, q)
    v = q[..., 1:]
    s = torch.linalg.norm(v, dim=-1, keepdim=True)
    ang = 2.0 * torch.atan2(s, q[..., :1])
    return torch.where(s > 1e-8, v * ang / s.clamp(min=1e-12), 2.0 * v)


def tquat_exp(r):
    torch = _torch()
    a = torch.linalg.norm(r, dim=-1, keepdim=True)
    s = torch.where(a > 1e-8, torch.sin(a * 0.5) / a.clamp(min=1e-12), torch.full_like(a, 0.5))
    return torch.cat([torch.cos(a * 0.5), r * s], dim=-1)


def tfk_matrix(rot, hips, parents, offsets):
    """local rotation matrices [..., J, 3, 3], hips position [..., 3], offsets [J, 3] tensor ->
    (global matrices [..., J, 3, 3], global positions [..., J, 3])."""
    torch = _torch()
    gr, gp = [], []
    for j, p in enumerate(parents):
        if p < 0:
            gr.append(rot[..., j, :, :])
            gp.append(hips)
        else:
            gr.append(torch.matmul(gr[p], rot[..., j, :, :]))
            gp.append(gp[p] + torch.matmul(gr[p], offsets[j]))
    return torch.stack(gr, -3), torch.stack(gp, -2)


def tfk_quat(q, hips, parents, offsets):
    """local quaternions [..., J, 4] -> (global quaternions, positions)."""
    torch = _torch()
    gq, gp = [], []
    for j, p in enumerate(parents):
        if p < 0:
            gq.append(q[..., j, :])
            gp.append(hips)
        else:
            gq.append(tquat_mul(gq[p], q[..., j, :]))
            gp.append(gp[p] + tquat_rotate(gq[p], offsets[j].expand_as(hips)))
    return torch.stack(gq, -2), torch.stack(gp, -2)


def tyaw_quat(forward_xz):
    """Unit ground directions [..., 2] (x, z) -> the rotation about +Y taking +Z to them [..., 4]."""
    torch = _torch()
    yaw = torch.atan2(forward_xz[..., 0], forward_xz[..., 1])
    z = torch.zeros_like(yaw)
    return torch.stack([torch.cos(yaw * 0.5), z, torch.sin(yaw * 0.5), z], -1)


def tfacing(hips_quat, fallback=None):
    """Hips world rotation [..., 4] -> unit ground facing [..., 2] (x, z): the Hips' local +Z on the floor."""
    torch = _torch()
    fw = tquat_rotate(hips_quat, hips_quat.new_tensor(FORWARD_AXIS).expand(hips_quat.shape[:-1] + (3,)))
    g = torch.stack([fw[..., 0], fw[..., 2]], -1)
    n = torch.linalg.norm(g, dim=-1, keepdim=True)
    fb = g.new_tensor([0.0, 1.0]).expand_as(g) if fallback is None else fallback
    return torch.where(n > 1e-3, g / n.clamp(min=1e-12), fb)


def tcanonical(hips, hips_quat, frame):
    """The canonical frame of a batch of windows: the Hips' ground projection at `frame` to the origin,
    its facing to +z. hips [B, T, 3], hips_quat [B, T, 4] (world) -> (new hips, new hips_quat, inverse
    yaw quaternion [B, 4], ground origin [B, 3])."""
    origin = hips[:, frame].clone()
    origin[:, 1] = 0
    yaw = tyaw_quat(tfacing(hips_quat[:, frame]))
    inv = tquat_conj(yaw)[:, None]
    h = tquat_rotate(inv.expand(hips.shape[:-1] + (4,)), hips - origin[:, None])
    hq = tquat_mul(inv.expand_as(hips_quat), hips_quat)
    return h, hq, inv[:, 0], origin


def remove_quat_discontinuities(q, dim=-3):
    """Flip signs along time (dim) so neighbouring quaternions lie in the same hemisphere (the first
    frame keeps its sign)."""
    import torch
    qm = q.movedim(dim, 0)
    d = (qm[1:] * qm[:-1]).sum(-1, keepdim=True)
    s = torch.cat([torch.ones_like(d[:1]), torch.where(d < 0, -torch.ones_like(d), torch.ones_like(d))], 0)
    return (qm * torch.cumprod(s, 0)).movedim(0, dim)


def facing_axis_check(hips, quats):
    """Mean cosine between each local axis of the Hips (projected on the floor) and the ground velocity,
    over moving frames: the forward axis has the largest (data README: +Z)."""
    v = np.zeros_like(hips)
    v[1:] = hips[1:] - hips[:-1]
    g = v[:, [0, 2]]
    speed = np.linalg.norm(g, axis=-1)
    ok = speed > 0.5 / FPS
    out = {}
    for name, ax in (("+X", [1, 0, 0]), ("+Y", [0, 1, 0]), ("+Z", [0, 0, 1])):
        a = quat_rotate(quats[:, 0], np.broadcast_to(np.array(ax, float), hips.shape))[:, [0, 2]]
        n = np.linalg.norm(a, axis=-1)
        c = (a * g).sum(-1) / np.maximum(n * speed, 1e-9)
        out[name] = float(c[ok].mean()) if ok.any() else math.nan
    return out
