#!/usr/bin/env python3
"""Reads an exported file with h5py the way robomimic's SequenceDataset indexes one, and checks
its keys, shapes and dtypes: usage robomimic_layout.py FILE OBS_KEY[,OBS_KEY...] ACTION_DIM.
Prints one line per check that fails and exits 1, or prints "ok" and the demo count."""
import json
import sys

import h5py
import numpy as np


def main():
    path, keys, act_dim = sys.argv[1], sys.argv[2].split(","), int(sys.argv[3])
    bad = []
    with h5py.File(path, "r") as f:
        demos = sorted(f["data"].keys(), key=lambda k: int(k[5:]))  # as SequenceDataset sorts them
        env_args = json.loads(f["data"].attrs["env_args"])
        for k in ("env_name", "type", "env_kwargs"):
            if k not in env_args:
                bad.append("env_args lacks " + k)
        total = 0
        for ep in demos:
            n = int(f["data/{}".format(ep)].attrs["num_samples"])
            total += n
            for k in keys:
                d = f["data/{}/obs/{}".format(ep, k)]
                if d.shape[0] != n or d.ndim != 2 or d.dtype != np.float64:
                    bad.append("%s obs/%s: shape %s dtype %s" % (ep, k, d.shape, d.dtype))
            a = f["data/{}/actions".format(ep)]
            if a.shape != (n, act_dim) or a.dtype != np.float64:
                bad.append("%s actions: shape %s dtype %s" % (ep, a.shape, a.dtype))
            dones = f["data/{}/dones".format(ep)][()]
            if dones.shape != (n,) or dones[-1] != 1 or dones[:-1].any():
                bad.append("%s dones: %s" % (ep, dones))
            # A sequence of 10 from index 0 (SequenceDataset's get_sequence_from_demo), padded
            # by repeating the last sample.
            seq = f["data/{}/actions".format(ep)][0:min(10, n)]
            if seq.shape[0] != min(10, n):
                bad.append("%s: a slice of actions has %d rows" % (ep, seq.shape[0]))
        if total != int(f["data"].attrs["total"]):
            bad.append("total %d, the demos hold %d" % (int(f["data"].attrs["total"]), total))
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print("ok %d demos" % len(demos))


if __name__ == "__main__":
    main()
