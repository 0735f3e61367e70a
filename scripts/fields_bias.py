#!/usr/bin/env python3
"""Bulk sigma_yy of fields files against the top plate's force over the same strain window
(docs/homogenization.md, "In-run fields": the snapshots' bias beside the in-run one's).

    /usr/bin/python3 scripts/fields_bias.py RUN.h5 FIELDS.h5 [FIELDS.h5 ...]

The bulk: the profile bins farther than the 1D kernel support + one mean radius from the
plates' disks (their mean positions over the run's last snapshot). The plate force is the
mean of the time series' F_n (each sample the mean over its interval, so every step counts)
over the fields' window; its error is a batch-means error over 10 batches.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def read(reader, path):
    try:
        return reader(path)
    except gouge.FormatError as e:
        sys.exit(f"fields_bias.py: {e}")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    run = read(gouge.read_run, sys.argv[1])
    strain, fn = (run.series(k, gouge.Stage.SHEAR) for k in ("shear_strain", "force_normal"))
    last = run.snapshot(-1)
    y, r, kind = last["particles/position"][:, 1], last["particles/radius"], last["particles/kind"]
    bottom, top = (y + r)[kind == 1].max(), (y - r)[kind == 2].min()
    for name in sys.argv[2:]:
        g = read(gouge.read_fields, name)
        length = g.attrs["cell_length"]
        py, syy = g["profile/y"], g["profile/stress_yy"]
        err = g["profile_error/stress_yy"] if "profile_error" in g else np.full_like(syy, np.nan)
        w = g["window/shear_strain"]
        margin = g.attrs["support_1d"] + g.attrs["mean_radius"]
        method = g["profile_error"].attrs["method"] if "profile_error" in g else "none"
        lo, hi = w.min(), w.max()
        sel = (strain >= lo) & (strain <= hi)
        plate = fn[sel] / length
        batches = np.array_split(plate, 10)
        plate_err = np.std([b.mean() for b in batches], ddof=1) / np.sqrt(10)
        bulk = (py > bottom + margin) & (py < top - margin)
        sigma = syy[bulk].mean()
        print("%s: %d window entries over strain %.3f..%.3f; bulk sigma_yy %.6g +- %.2g (mean bin error, %s); "
              "plate F_n/L %.6g +- %.2g; ratio %.4f" %
              (name, len(w), lo, hi, sigma, np.nanmean(err[bulk]), method,
               plate.mean(), plate_err, sigma / plate.mean()))


if __name__ == "__main__":
    main()
