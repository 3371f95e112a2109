#!/usr/bin/env python3
"""PyTorch peer for `copycat bench nn`: the same networks and iterations as the C++ side.

Prints one JSON object per measurement on stdout. Run by the benchmark (alternating with the
C++ side) but also usable alone:
    /usr/bin/python3 bench/torch_peer.py --mode fca --threads 1 --seconds 2
Architecture (authors' code, DESIGN §5): E = Linear(in,300,no bias)-BN-LReLU(0.2),
[Linear(300,300)-BN-LReLU(0.2)] x2, Linear(300, 2*100) (mu, log var: the information
bottleneck); F = LReLU-Linear(100,300)-LReLU-Linear(300,act); D = LReLU-Linear(100+act,300)-
LReLU-Linear(300,act). Adam(0.5, 0.999); one D step then one E/F step per iteration.
Mode hscic: PALR's penalty HSCIC(x, y | z) and its gradient in x by autograd, on a batch of
--batch (PALR: 1024) embeddings of --emb dims and --act-dim actions, in --dtype (PALR's code:
float32); Gaussian kernels of width 1, ridge 1e-5 (docs/methods.md).
"""
import argparse
import json
import os
import sys
import time

import torch
from torch import nn


def encoder(inp, width, emb):
    return nn.Sequential(
        nn.Linear(inp, width, bias=False), nn.BatchNorm1d(width), nn.LeakyReLU(0.2),
        nn.Linear(width, width), nn.BatchNorm1d(width), nn.LeakyReLU(0.2),
        nn.Linear(width, width), nn.BatchNorm1d(width), nn.LeakyReLU(0.2),
        nn.Linear(width, emb))


def head(inp, width, out):
    return nn.Sequential(nn.LeakyReLU(0.2), nn.Linear(inp, width), nn.LeakyReLU(0.2),
                         nn.Linear(width, out))


def sse(pred, target):
    return ((pred - target) ** 2).sum(-1).mean()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--mode", choices=["fca", "bc_oh", "infer", "hscic"], required=True)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=2.0)
    p.add_argument("--obs", type=int, default=5)
    p.add_argument("--history", type=int, default=2)
    p.add_argument("--act", type=int, default=3)
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("--width", type=int, default=300)
    p.add_argument("--emb", type=int, default=100)
    p.add_argument("--alpha", type=float, default=2.0)
    p.add_argument("--kl", type=float, default=1e-3)
    p.add_argument("--noise", type=float, default=0.0)
    p.add_argument("--dtype", choices=["float32", "float64"], default="float32")
    args = p.parse_args()
    if args.mode == "hscic":
        return hscic_main(args)

    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    inp = args.obs * args.history
    bottleneck = args.mode != "bc_oh"
    E = encoder(inp, args.width, 2 * args.emb if bottleneck else args.emb)
    F = head(args.emb, args.width, args.act)
    D = head(args.emb + args.act, args.width, args.act)
    opt_e = torch.optim.Adam(E.parameters(), lr=2e-4, betas=(0.5, 0.999))
    opt_f = torch.optim.Adam(F.parameters(), lr=2e-4, betas=(0.5, 0.999))
    opt_d = torch.optim.Adam(D.parameters(), lr=4e-4, betas=(0.5, 0.999))

    n = 4096
    X = torch.randn(n, inp)
    A = torch.randn(n, args.act)
    A_prev = torch.randn(n, args.act)

    def batch(i):
        idx = torch.randint(0, n, (args.batch,))
        return X[idx], A[idx], A_prev[idx]

    def fca_iteration(i):
        x, a, a_prev = batch(i)
        h = E(x)
        mu, logvar = h[:, :args.emb], h[:, args.emb:]
        z = mu + torch.exp(0.5 * logvar) * torch.randn_like(mu)
        # D step on the detached (optionally noised) embedding.
        d_in = mu.detach()
        if args.noise > 0:
            d_in = d_in + args.noise * torch.randn_like(d_in)
        loss_d = sse(D(torch.cat([d_in, a], 1)), a_prev)
        opt_d.zero_grad()
        loss_d.backward()
        opt_d.step()
        # E/F step: BC + KL - alpha * adversary.
        adv = sse(D(torch.cat([mu, a], 1)), a_prev)
        kl = (-0.5 * (1 + logvar - mu ** 2 - logvar.exp()).sum(-1)).mean()
        loss = sse(F(z), a) + args.kl * kl - args.alpha * adv
        opt_e.zero_grad()
        opt_f.zero_grad()
        loss.backward()
        opt_e.step()
        opt_f.step()

    def bc_iteration(i):
        x, a, _ = batch(i)
        loss = sse(F(E(x)), a)
        opt_e.zero_grad()
        opt_f.zero_grad()
        loss.backward()
        opt_e.step()
        opt_f.step()

    result = {"peer": "pytorch", "mode": args.mode, "threads": torch.get_num_threads(),
              "torch": torch.__version__,
              "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE", ""),
              "blas": torch.__config__.show().split("BLAS_INFO=")[-1].split(",")[0]
              if "BLAS_INFO=" in torch.__config__.show() else "unknown"}
    if args.mode == "infer":
        E.eval()
        F.eval()
        x = X[:1]
        lat = []
        with torch.no_grad():
            for _ in range(200):
                F(E(x)[:, :args.emb])
            end = time.perf_counter() + args.seconds
            while time.perf_counter() < end:
                t0 = time.perf_counter()
                F(E(x)[:, :args.emb])
                lat.append((time.perf_counter() - t0) * 1e6)
        lat.sort()
        result.update(p50_us=lat[len(lat) // 2], p99_us=lat[int(len(lat) * 0.99)], samples=len(lat))
    else:
        step = fca_iteration if args.mode == "fca" else bc_iteration
        for i in range(20):
            step(i)
        iters = 0
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < args.seconds:
            step(iters)
            iters += 1
        result.update(iters_per_s=iters / (time.perf_counter() - t0), iterations=iters)
    print(json.dumps(result))
    sys.stdout.flush()


def hscic_main(args):
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    dt = getattr(torch, args.dtype)
    n = args.batch
    z = torch.randn(n, args.act, dtype=dt)
    y = 0.8 * z + 0.6 * torch.randn(n, args.act, dtype=dt)
    x = (0.1 * torch.randn(n, args.emb, dtype=dt)).requires_grad_()
    eye = torch.eye(n, dtype=dt)

    def kernel(u):
        return torch.exp(-torch.cdist(u, u) ** 2)

    def step():
        kx, ky, kz = kernel(x), kernel(y), kernel(z)
        w = torch.linalg.solve(kz + 1e-5 * n * eye, kz)
        kxw, kyw = kx @ w, ky @ w
        terms = ((w * ((kx * ky) @ w)).sum(0) - 2 * (w * kxw * kyw).sum(0)
                 + (w * kxw).sum(0) * (w * kyw).sum(0))
        x.grad = None
        terms.mean().backward()

    for _ in range(2):
        step()
    iters = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < args.seconds or iters < 3:
        step()
        iters += 1
    print(json.dumps({"peer": "pytorch", "mode": "hscic", "dtype": args.dtype, "n": n,
                      "threads": torch.get_num_threads(), "torch": torch.__version__,
                      "evals_per_s": iters / (time.perf_counter() - t0), "evaluations": iters}))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
