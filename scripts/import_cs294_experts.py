#!/usr/bin/python3
"""Brings the Berkeley CS294 homework-1 experts (the experts of the paper's authors) into
this project: reads each <Env>-v2.pkl (openai/imitation GaussianPolicy: obs Standardizer,
tanh FeedforwardNet, linear output, per-dimension log std), writes its weights as the YAML
that `copycat import-expert` reads, and runs that to write experts/<robot>/cs294.ckpt.

  scripts/import_cs294_experts.py PKL_DIR [--out-root DIR] [--copycat BIN]

PKL_DIR holds Hopper-v2.pkl ... (hw1/experts/ of berkeleydeeprlcourse/homework; the
authors' repository ships the same Hopper file as data/experts/Hopper-v1.pkl).

One adaptation, printed when it applies: an input that was constant and non-zero in the
expert's training data (std <= 1e-5; Humanoid's body masses in `cinert`, which MuJoCo 1.31
computed differently for capsules) gets as its mean the constant this project's model
gives, read from `copycat envs --rollout`. Left as recorded, (x - mean) / (0 + 1e-6) turns a
0.6 kg difference into an input of 6e5 and the Humanoid falls within 80 steps."""
import argparse
import os
import pickle
import subprocess
import sys
import tempfile

import numpy as np

ROBOTS = {"Hopper": "hopper", "Walker2d": "walker2d", "HalfCheetah": "half_cheetah",
          "Ant": "ant", "Humanoid": "humanoid", "Reacher": "reacher"}


def numbers(a):
    return "[" + ", ".join(repr(float(x)) for x in np.asarray(a, dtype=np.float64).ravel()) + "]"


def affine(layer):
    (name,) = layer.keys()
    if name != "AffineLayer":
        raise ValueError("expected an AffineLayer, got " + name)
    return np.asarray(layer[name]["W"]), np.asarray(layer[name]["b"]).ravel()


def first_observation(copycat, robot):
    """The full observation after the first step of `copycat envs --rollout` (the last
    obs_dim columns of its first data row)."""
    out = subprocess.run([copycat, "envs", "--rollout", robot, "--steps", "1"], check=True,
                         capture_output=True, text=True).stdout.strip().splitlines()
    return np.array([float(x) for x in out[1].split(",")])


def weights_yaml(pkl_path, robot, copycat="copycat"):
    with open(pkl_path, "rb") as f:
        data = pickle.load(f, encoding="latin1")
    nonlin = data["nonlin_type"]
    (kind,) = [k for k in data if k != "nonlin_type"]
    if kind != "GaussianPolicy":
        raise ValueError(f"{pkl_path}: policy type {kind}, expected GaussianPolicy")
    p = data[kind]
    norm = p["obsnorm"]["Standardizer"]
    mean = np.asarray(norm["mean_1_D"], dtype=np.float64).ravel()
    meansq = np.asarray(norm["meansq_1_D"], dtype=np.float64).ravel()
    std = np.sqrt(np.maximum(0.0, meansq - mean * mean))
    constant = np.where((std <= 1e-5) & (mean != 0))[0]
    if constant.size:
        sim = first_observation(copycat, robot)[-mean.size:]
        for i in constant:
            print(f"import_cs294_experts: {robot} input {i} was constant {mean[i]:.6g} in training; "
                  f"this model gives {sim[i]:.6g}: mean set to it", file=sys.stderr)
        mean[constant] = sim[constant]
    hidden = p["hidden"]["FeedforwardNet"]
    layers = [affine(hidden[k]) for k in sorted(hidden)] + [affine(p["out"])]
    lines = [f"robot: {robot}",
             f"source: \"CS294 hw1 expert {os.path.basename(pkl_path)} (berkeleydeeprlcourse/homework)\"",
             f"activation: {nonlin}",
             "obs_mean: " + numbers(mean),
             "obs_std: " + numbers(std),
             "log_std: " + numbers(p["logstdevs_1_Da"]),
             "layers:"]
    for w, b in layers:
        lines.append(f"  - {{in: {w.shape[0]}, out: {w.shape[1]}, W: {numbers(w)}, b: {numbers(b)}}}")
    return "\n".join(lines) + "\n"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pkl_dir")
    ap.add_argument("--out-root", default=os.path.join(here, "..", "experts"))
    ap.add_argument("--copycat", default="copycat")
    a = ap.parse_args()
    done = 0
    for env, robot in ROBOTS.items():
        pkl = os.path.join(a.pkl_dir, env + "-v2.pkl")
        if not os.path.exists(pkl):
            pkl = os.path.join(a.pkl_dir, env + "-v1.pkl")
        if not os.path.exists(pkl):
            print(f"import_cs294_experts: no {env}-v2.pkl or -v1.pkl in {a.pkl_dir}; skipped", file=sys.stderr)
            continue
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            f.write(weights_yaml(pkl, robot, a.copycat))
            tmp = f.name
        try:
            out = os.path.join(a.out_root, robot, "cs294.ckpt")
            os.makedirs(os.path.dirname(out), exist_ok=True)
            subprocess.run([a.copycat, "import-expert", "--weights", tmp, "--out", out], check=True)
            done += 1
        finally:
            os.unlink(tmp)
    if done == 0:
        sys.exit("import_cs294_experts: nothing imported")


if __name__ == "__main__":
    main()
