#!/usr/bin/python3
"""The Progressive Mask Transformer (Story-to-Motion, appendix A) in PyTorch: the reference that
include/s2m/nn/progressive_mask_transformer.hpp reproduces, the weights-file writer and the ONNX
export. Runs on torch 1.13 (Debian 12) and torch 2.x.

A window is T frames of D_in = S + 1 values: a frame's state (S values) and a last column that is 1
for a frame to generate and 0 for a known frame. See the C++ header for the whole definition; the two
must stay the same network.

  /usr/bin/python3 tools/train/model.py --random d256_l6 --out build/nn/d256_l6   # random weights: .safetensors + .onnx
"""
import argparse
import json
import math
import os
import struct
import sys

import torch
from torch import nn

HIDDEN_LOGIT = -1e9  # masked attention logits: exp() gives exactly 0 without infinities


class Attention(nn.Module):
    def __init__(self, d_model, heads):
        super().__init__()
        self.heads = heads
        self.qkv = nn.Linear(d_model, 3 * d_model)
        self.out = nn.Linear(d_model, d_model)

    def forward(self, x, mask, rel_pos, rel_index):
        # x [B, T, d]; mask [B, T, T] additive or None; rel_pos [2Tm-1, dh]; rel_index [T, T]
        b, t, d = x.shape
        dh = d // self.heads
        q, k, v = self.qkv(x).split(d, dim=-1)
        q = q.reshape(b, t, self.heads, dh).transpose(1, 2)  # [B, H, T, dh]
        k = k.reshape(b, t, self.heads, dh).transpose(1, 2)
        v = v.reshape(b, t, self.heads, dh).transpose(1, 2)
        logits = torch.matmul(q, k.transpose(-1, -2))  # [B, H, T, T]
        qr = torch.matmul(q, rel_pos.transpose(0, 1))  # [B, H, T, 2Tm-1]
        logits = logits + torch.gather(qr, -1, rel_index.expand(b, self.heads, t, t))
        logits = logits * (1.0 / math.sqrt(dh))
        if mask is not None:
            logits = logits + mask.unsqueeze(1)
        p = torch.softmax(logits, dim=-1)
        ctx = torch.matmul(p, v).transpose(1, 2).reshape(b, t, d)
        return self.out(ctx)


class Layer(nn.Module):
    def __init__(self, d_model, heads, ffn, dropout=0.0):
        super().__init__()
        self.norm1 = nn.LayerNorm(d_model)
        self.attn = Attention(d_model, heads)
        self.norm2 = nn.LayerNorm(d_model)
        self.ffn = nn.Sequential(nn.Linear(d_model, ffn), nn.ReLU(), nn.Linear(ffn, d_model))
        # residual dropout, training only (no parameters: the weights file and the C++ network are unchanged)
        self.drop = nn.Dropout(dropout)

    def forward(self, h, mask, rel_pos, rel_index):
        h = h + self.drop(self.attn(self.norm1(h), mask, rel_pos, rel_index))
        return h + self.drop(self.ffn(self.norm2(h)))


def central_hidden(generate, step, steps):
    """generate [B, T] bool -> hidden [B, T] bool: of each row's n frames to generate (in order), the
    central n - floor(n * step / steps)."""
    g = generate.long()
    n = g.sum(dim=1, keepdim=True)
    hide = n - torch.div(n * step, steps, rounding_mode="floor")
    first = torch.div(n - hide, 2, rounding_mode="floor")
    rank = torch.cumsum(g, dim=1) - 1
    return generate & (rank >= first) & (rank < first + hide)


def keyframe_distances(generate):
    """generate [B, T] bool -> [B, T, 2] float: frames to the nearest known frame at or before and at or
    after each frame (the window's edge where there is none)."""
    b, t = generate.shape
    idx = torch.arange(t, device=generate.device).expand(b, t)
    known = ~generate
    prev = torch.where(known, idx, torch.zeros_like(idx))
    prev = torch.cummax(prev, dim=1).values
    nxt = torch.where(known, idx, torch.full_like(idx, t - 1))
    nxt = torch.flip(torch.cummin(torch.flip(nxt, [1]), dim=1).values, [1])
    return torch.stack([idx - prev, nxt - idx], dim=-1).float()


def attention_masks(generate, steps):
    """[steps, B, T, T]: mask s hides (as keys) the frames central_hidden(generate, s, steps) gives."""
    b, t = generate.shape
    out = []
    for s in range(steps):
        hidden = central_hidden(generate, s, steps)
        m = torch.where(hidden, torch.full(hidden.shape, HIDDEN_LOGIT, device=generate.device),
                        torch.zeros(hidden.shape, device=generate.device))  # [B, T] per key
        out.append(m.unsqueeze(1).expand(b, t, t))
    return torch.stack(out)


class ProgressiveMaskTransformer(nn.Module):
    def __init__(self, state_width, d_model=256, heads=8, layers=6, ffn=512, max_tokens=81, iterations=3,
                 kpe_hidden=512, mask_schedule="iteration", dropout=0.0):
        super().__init__()
        assert d_model % heads == 0 and mask_schedule in ("iteration", "layer", "none")
        self.state_width, self.max_tokens, self.iterations = state_width, max_tokens, iterations
        self.mask_schedule = mask_schedule
        self.encoder = nn.Sequential(nn.Linear(state_width + 1, d_model), nn.PReLU(), nn.Linear(d_model, d_model))
        self.kpe = nn.Sequential(nn.Linear(2, kpe_hidden), nn.PReLU(), nn.Linear(kpe_hidden, d_model))
        self.step_embedding = nn.Parameter(torch.randn(iterations, d_model) * 0.02)
        self.rel_pos = nn.Parameter(torch.randn(2 * max_tokens - 1, d_model // heads) * 0.02)
        self.layers = nn.ModuleList([Layer(d_model, heads, ffn, dropout) for _ in range(layers)])
        self.final_norm = nn.LayerNorm(d_model)
        self.decoder = nn.Sequential(nn.Linear(d_model, d_model), nn.PReLU(), nn.Linear(d_model, state_width))

    def rel_index(self, t):
        i = torch.arange(t, device=self.rel_pos.device)
        return (i.unsqueeze(0) - i.unsqueeze(1) + self.max_tokens - 1)  # [T, T]: j - i + Tm - 1

    def masks_for(self, generate, passes):
        if self.mask_schedule == "iteration":
            return attention_masks(generate, passes)
        if self.mask_schedule == "layer":
            return attention_masks(generate, len(self.layers))
        return None

    def forward(self, x, kd=None, masks=None, passes=None, all_passes=False):
        """x [B, T, S+1] -> [B, T, S] (or the list of every pass's output with all_passes). kd and
        masks are computed from x's last column when not given (the ONNX export passes them in)."""
        passes = passes or self.iterations
        generate = x[..., -1] > 0.5
        if kd is None:
            kd = keyframe_distances(generate)
        if masks is None:
            masks = self.masks_for(generate, passes)
        rel_index = self.rel_index(x.shape[1])
        kp = self.kpe(kd)  # the same for every pass
        cur, outs = x, []
        for it in range(passes):
            state = self.run_pass(cur, kp, masks, it, rel_index)
            outs.append(state)
            cur = torch.cat([state, x[..., -1:]], dim=-1)
        return outs if all_passes else outs[-1]

    def run_pass(self, cur, kp, masks, it, rel_index):
        """Pass it of the network: cur [B, T, S+1] (the state so far and the generate column), kp the
        keyframe-distance embedding -> the new state [B, T, S] (known frames copied from cur)."""
        h = self.encoder(cur) + kp + self.step_embedding[it]
        for l, layer in enumerate(self.layers):
            m = None
            if self.mask_schedule == "iteration":
                m = masks[it]
            elif self.mask_schedule == "layer":
                m = masks[l]
            h = layer(h, m, self.rel_pos, rel_index)
        y = self.decoder(self.final_norm(h))
        return torch.where(cur[..., -1:] > 0.5, cur[..., :-1] + y, cur[..., :-1])

    def metadata(self):
        return {"format": "s2m-pmt-1", "mask_schedule": self.mask_schedule}


def write_safetensors(path, tensors, metadata=None):
    """tensors: name -> float tensor. Same layout as the safetensors library (name order, F32, 8-byte
    aligned header)."""
    header, blobs, offset = {}, [], 0
    if metadata:
        header["__metadata__"] = {k: str(v) for k, v in metadata.items()}
    for name in sorted(tensors):
        t = tensors[name].detach().to(torch.float32).contiguous().cpu()
        data = t.numpy().astype("<f4").tobytes()
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    h = json.dumps(header, separators=(",", ":")).encode()
    h += b" " * ((8 - (8 + len(h)) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(h)))
        f.write(h)
        for b in blobs:
            f.write(b)


def read_safetensors(path):
    """-> (tensors, metadata) of a float32 safetensors file; ValueError naming the file where it is not one."""
    size = os.path.getsize(path)
    with open(path, "rb") as f:
        head = f.read(8)
        n = struct.unpack("<Q", head)[0] if len(head) == 8 else 0
        if not 2 <= n <= size - 8:  # checked before reading: another file's first bytes can claim any length
            raise ValueError(f"{path}: not a safetensors file (header length {n}, file size {size})")
        try:
            header = json.loads(f.read(n))
        except ValueError as e:
            raise ValueError(f"{path}: not a safetensors file (header is not JSON: {e})") from None
        data = f.read()
    meta = header.pop("__metadata__", {})
    out = {}
    for name, e in header.items():
        if e.get("dtype") != "F32":
            raise ValueError(f"{path}: tensor {name}: dtype {e.get('dtype')}, only F32 is read")
        b, end = e["data_offsets"]
        if not 0 <= b <= end <= len(data):
            raise ValueError(f"{path}: tensor {name}: data_offsets {e['data_offsets']} outside the {len(data)} data bytes")
        out[name] = torch.frombuffer(bytearray(data[b:end]), dtype=torch.float32).reshape(e["shape"])
    return out, meta


def save(model, path):
    write_safetensors(path, model.state_dict(), model.metadata())


def save_with_metadata(model, path, extra):
    """save() plus more metadata keys: strings as they are, anything else as JSON (e.g. the trainer's
    "state_layout"). The tensor names and the keys save() writes stay the same."""
    meta = dict(model.metadata())
    for k, v in extra.items():
        meta[k] = v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))
    write_safetensors(path, model.state_dict(), meta)


def load(path):
    tensors, meta = read_safetensors(path)
    d = tensors["encoder.2.weight"].shape[0]
    dh = tensors["rel_pos"].shape[1]
    layers = 0
    while f"layers.{layers}.norm1.weight" in tensors:
        layers += 1
    model = ProgressiveMaskTransformer(
        state_width=tensors["decoder.2.weight"].shape[0], d_model=d, heads=d // dh, layers=layers,
        ffn=tensors["layers.0.ffn.0.weight"].shape[0], max_tokens=(tensors["rel_pos"].shape[0] + 1) // 2,
        iterations=tensors["step_embedding"].shape[0], kpe_hidden=tensors["kpe.0.weight"].shape[0],
        mask_schedule=meta.get("mask_schedule", "iteration"))
    model.load_state_dict(tensors)
    return model


class _Export(nn.Module):
    def __init__(self, model, passes):
        super().__init__()
        self.model, self.passes = model, passes

    def forward(self, x, kd, masks):
        return self.model(x, kd, masks, passes=self.passes)


def export_onnx(model, path, tokens=None, passes=None, dynamic_tokens=False):
    """ONNX (opset 17) with inputs x [1, T, S+1], kd [1, T, 2] and masks [P, 1, T, T] (P = passes, or
    layers for the "layer" schedule): the window's bookkeeping stays outside the graph, as in C++.
    T is fixed (tokens, default the model's window) unless dynamic_tokens: then any T up to the
    model's window runs (a window at its own length, no padding: what the trained weights ship with)."""
    tokens = tokens or model.max_tokens
    passes = passes or model.iterations
    model.eval()
    x = torch.randn(1, tokens, model.state_width + 1)
    x[..., -1] = 0
    x[:, 10:tokens - 1, -1] = 1
    gen = x[..., -1] > 0.5
    kd = keyframe_distances(gen)
    masks = model.masks_for(gen, passes)
    if masks is None:
        masks = torch.zeros(passes, 1, tokens, tokens)
    axes = {"x": {1: "T"}, "kd": {1: "T"}, "masks": {2: "T", 3: "T"}, "y": {1: "T"}} if dynamic_tokens else None
    torch.onnx.export(_Export(model, passes), (x, kd, masks), path, opset_version=17,
                      input_names=["x", "kd", "masks"], output_names=["y"], do_constant_folding=True,
                      dynamic_axes=axes)


def write_inputs(model, path, passes, seed):
    """A window shaped as the one export_onnx traces with (frames 0-9 and T-1 known, random states from a
    generator of its own, so that the weights and exports do not depend on this option), the graph's
    other inputs for it, and torch's output for each pass count."""
    g = torch.Generator().manual_seed(seed + 1)
    t = model.max_tokens
    x = torch.randn(1, t, model.state_width + 1, generator=g)
    x[..., -1] = 0
    x[:, 10:t - 1, -1] = 1
    gen = x[..., -1] > 0.5
    kd = keyframe_distances(gen)
    tensors = {"x": x, "kd": kd}
    model.eval()
    with torch.no_grad():
        for p in passes:
            masks = model.masks_for(gen, p)
            if masks is None:
                masks = torch.zeros(p, 1, t, t)
            tensors[f"masks_r{p}"] = masks
            tensors[f"y_r{p}"] = model(x, kd, masks, passes=p)
    write_safetensors(path, tensors, {"format": "s2m-pmt-inputs-1"})


SIZES = {  # the benchmark's two sizes (issue: d_model / heads / layers / FFN)
    "d256_l6": dict(d_model=256, heads=8, layers=6, ffn=512),
    "d128_l4": dict(d_model=128, heads=4, layers=4, ffn=512),
}
BANDAI_STATE = 22 * 6 + 3 + 4  # 22 joints' 6D rotations, root position, four contacts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--random", choices=sorted(SIZES), help="a network of this size with random weights")
    ap.add_argument("--passes", type=int, nargs="*", default=[1, 3], help="ONNX exports to write, one per pass count")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", required=True, help="output path without extension")
    ap.add_argument("--inputs", help="also write this safetensors file: a window x [1, T, S+1] (frames 0-9 and T-1 "
                    "known), its kd [1, T, 2], and for each of --passes P its masks_rP [P, 1, T, T] and torch's output "
                    "y_rP [1, T, S] (bench/nn_compare.sh feeds these to every runtime)")
    a = ap.parse_args()
    torch.manual_seed(a.seed)
    model = ProgressiveMaskTransformer(BANDAI_STATE, **SIZES[a.random])
    save(model, a.out + ".safetensors")
    for p in a.passes:
        export_onnx(model, f"{a.out}_r{p}.onnx", passes=p)
    if a.inputs:
        write_inputs(model, a.inputs, a.passes, a.seed)
    print(json.dumps({"weights": a.out + ".safetensors", "onnx": [f"{a.out}_r{p}.onnx" for p in a.passes],
                      "parameters": sum(p.numel() for p in model.parameters())}))


if __name__ == "__main__":
    sys.exit(main())
