#!/usr/bin/python3
"""Writes the parity fixture of the nn kernels (tests/fixtures/nn/): a small Progressive Mask
Transformer with random weights (pmt_tiny.safetensors) and windows with PyTorch's outputs
(pmt_tiny_cases.safetensors) that tests/nn/test_pmt.cpp reproduces natively and in WebAssembly.

  /usr/bin/python3 tools/train/make_parity_fixture.py tests/fixtures/nn
"""
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import model as m  # noqa: E402


def randomise(net, gen):
    with torch.no_grad():
        for name, p in net.named_parameters():
            if name.endswith("norm1.weight") or name.endswith("norm2.weight") or name == "final_norm.weight":
                p.copy_(1 + 0.2 * torch.randn(p.shape, generator=gen))
            elif ".1.weight" in name and p.numel() == 1:  # PReLU slopes
                p.copy_(torch.rand(p.shape, generator=gen) * 0.5)
            else:
                p.copy_(0.12 * torch.randn(p.shape, generator=gen))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "tests/fixtures/nn"
    os.makedirs(out, exist_ok=True)
    gen = torch.Generator().manual_seed(7)
    state, tokens = 13, 24
    net = m.ProgressiveMaskTransformer(state, d_model=32, heads=4, layers=2, ffn=48, max_tokens=tokens,
                                       iterations=3, kpe_hidden=24)
    randomise(net, gen)
    net.eval()
    m.save(net, os.path.join(out, "pmt_tiny.safetensors"))

    def window(t, generate):
        x = torch.randn(1, t, state + 1, generator=gen)
        x[0, :, -1] = torch.tensor(generate, dtype=torch.float32)
        return x

    ctx = [0] * 10
    cases = [  # name, schedule, passes, tokens, generate flags
        ("iteration_r3", "iteration", 3, 24, ctx + [1] * 13 + [0]),
        ("iteration_r1", "iteration", 1, 24, ctx + [1] * 13 + [0]),
        ("iteration_r2_short", "iteration", 2, 16, ctx + [1] * 5 + [0]),
        ("iteration_r3_scattered", "iteration", 3, 20, [0, 1, 0, 0, 1, 1, 0, 1, 1, 1, 0, 0, 1, 1, 1, 1, 1, 0, 1, 0]),
        ("none_r3", "none", 3, 24, ctx + [1] * 13 + [0]),
        ("none_r1", "none", 1, 24, ctx + [1] * 13 + [0]),
        ("layer_r1", "layer", 1, 24, ctx + [1] * 13 + [0]),
        ("iteration_r3_nothing_missing", "iteration", 3, 12, [0] * 12),
    ]
    tensors = {}
    with torch.no_grad():
        for name, schedule, passes, t, flags in cases:
            assert len(flags) == t
            net.mask_schedule = schedule
            x = window(t, flags)
            y = net(x, passes=passes)
            tensors[name + ".x"] = x[0]
            tensors[name + ".y"] = y[0]
            print(name, "max |y|", float(y.abs().max()))
    meta = {c[0]: f"{c[1]} {c[2]}" for c in cases}
    m.write_safetensors(os.path.join(out, "pmt_tiny_cases.safetensors"), tensors, meta)

    # The smallest network (a few kB): fuzz_nn's seed that loads, under libFuzzer's 64 kB input limit.
    small = m.ProgressiveMaskTransformer(3, d_model=8, heads=2, layers=1, ffn=8, max_tokens=6, iterations=2, kpe_hidden=4)
    randomise(small, gen)
    m.save(small, os.path.join(out, "pmt_min.safetensors"))


if __name__ == "__main__":
    main()
