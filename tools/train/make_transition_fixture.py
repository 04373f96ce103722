#!/usr/bin/python3
"""Writes the parity fixture of include/s2m/blend/pmt_transition.hpp (tests/fixtures/nn/): a small
network with random weights but the real state layout (pmt_layout.safetensors: 133 state values,
the train split's mean/std, the Bandai skeleton), and one window of a repeat-test take with what the
training code (windows.py: canonical frame, placeholder, normalisation; model.py) makes of it
(pmt_layout_case.safetensors): the window's local quaternions and Hips positions, the network's
input, and the generated frames back in world space. tests/blend/test_pmt_transition.cpp builds the
same input from the poses and must give the same frames.

  /usr/bin/python3 tools/train/make_transition_fixture.py build/train/bandai_test.npz build/train/bandai_train.npz tests/fixtures/nn
"""
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bandai as B  # noqa: E402
import make_parity_fixture as P  # noqa: E402
import model as M  # noqa: E402
import windows as W  # noqa: E402

TAKE = "dataset-2_walk_normal_010.bvh"  # a repeat-test take
N = 20


def main():
    test_npz, train_npz, out = sys.argv[1:4]
    zt, ztr = np.load(test_npz), np.load(train_npz)
    takes = W.Takes(zt, parts={"repeat"})
    i = takes.names.index(TAKE)
    t = W.CONTEXT + N + 1
    start = int(takes.take_start[i])  # the take's first frame: contacts use the same velocities as the packed take
    q, h, c = takes.gather([start], t)
    mean, std = torch.tensor(ztr["feature_mean"]), torch.tensor(ztr["feature_std"])
    win = W.Window(q, h, c, N, mean, std, takes.offsets, takes.skeleton["parents"])

    gen = torch.Generator().manual_seed(11)
    net = M.ProgressiveMaskTransformer(W.STATE, d_model=16, heads=2, layers=1, ffn=16, max_tokens=W.MAX_TOKENS,
                                       iterations=3, kpe_hidden=8)
    P.randomise(net, gen)
    with torch.no_grad():  # a small residual, so the output is still a pose near the placeholder
        net.decoder[2].weight.mul_(0.05)
        net.decoder[2].bias.mul_(0.05)
    net.eval()
    layout = W.state_layout(ztr["feature_mean"], ztr["feature_std"], takes.skeleton)
    M.save_with_metadata(net, os.path.join(out, "pmt_layout.safetensors"),
                         {"state_layout": layout, "license": "random weights; the layout's statistics come from the "
                                                             "Bandai train split (CC BY-NC 4.0)"})
    with torch.no_grad():
        y = net(win.x)
    st = y * std + mean
    rot, _, _ = win.positions_of_state(st)
    qc = B.tmatrix_to_quat(rot)  # canonical, local (the Hips': canonical world)
    qw, hw = W.to_world(qc, st[..., W.ROOT], win.inv, win.origin)
    g = slice(W.CONTEXT, W.CONTEXT + N)
    tensors = {"window_quats": q[0], "window_hips": h[0], "input": win.x[0],
               "generated_quats": qw[0, g], "generated_hips": hw[0, g], "generated_contacts": st[0, g, W.CONTACT]}
    M.write_safetensors(os.path.join(out, "pmt_layout_case.safetensors"), tensors,
                        {"take": TAKE, "first_frame": "0", "transition": str(N),
                         "license": "poses from the Bandai Namco Research Motion Dataset, CC BY-NC 4.0"})
    print({k: list(v.shape) for k, v in tensors.items()})


if __name__ == "__main__":
    main()
