#!/usr/bin/env python3
"""Bulk sigma_yy of fields files against the top plate's force over the same strain window
(docs/homogenization.md, "In-run fields": the snapshots' bias beside the in-run one's).

    /usr/bin/python3 scripts/fields_bias.py RUN.h5 FIELDS.h5 [FIELDS.h5 ...]

The bulk: the profile bins farther than the 1D kernel support + one mean radius from the
plates' disks (their mean positions over the run's last snapshot). The plate force is the
mean of the time series' F_n (each sample the mean over its interval, so every step counts)
over the fields' window; its error is a batch-means error over 10 batches.
"""
import sys

import h5py
import numpy as np


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    with h5py.File(sys.argv[1], "r") as f:
        ts = f["timeseries"]
        stage, strain, fn = ts["stage"][:], ts["shear_strain"][:], ts["force_normal"][:]
        last = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
        y, r, kind = last["particles/position"][:, 1], last["particles/radius"][:], last["particles/kind"][:]
    bottom, top = (y + r)[kind == 1].max(), (y - r)[kind == 2].min()
    for name in sys.argv[2:]:
        with h5py.File(name, "r") as g:
            length, p0 = g.attrs["cell_length"], None
            py, syy = g["profile/y"][:], g["profile/stress_yy"][:]
            err = g["profile_error/stress_yy"][:] if "profile_error" in g else np.full_like(syy, np.nan)
            w = g["window/shear_strain"][:]
            margin = g.attrs["support_1d"] + g.attrs["mean_radius"]
            method = g["profile_error"].attrs["method"] if "profile_error" in g else "none"
        lo, hi = w.min(), w.max()
        sel = (stage == 2) & (strain >= lo) & (strain <= hi)
        plate = fn[sel] / length
        batches = np.array_split(plate, 10)
        plate_err = np.std([b.mean() for b in batches], ddof=1) / np.sqrt(10)
        bulk = (py > bottom + margin) & (py < top - margin)
        sigma = syy[bulk].mean()
        print("%s: %d window entries over strain %.3f..%.3f; bulk sigma_yy %.6g +- %.2g (mean bin error, %s); "
              "plate F_n/L %.6g +- %.2g; ratio %.4f" %
              (name, len(w), lo, hi, sigma, np.nanmean(err[bulk]), method if isinstance(method, str) else method.decode(),
               plate.mean(), plate_err, sigma / plate.mean()))


if __name__ == "__main__":
    main()
