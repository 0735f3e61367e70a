#!/usr/bin/python3
"""RMS z of a calibration's weighted residuals by block: mu*(gamma), h(gamma) and the
profiles (calibration.h5 /residuals, in the order of docs/data-format-calibration.md: each
residual divided by its error, the profiles whitened), with the law and the Birge ratio;
and the mean z of mu* over gamma <= 0.2, the peak of a dense packing (model - DEM: negative
where the model lies below the DEM's peak).

usage: calibration_rms_z.py CALIBRATION.h5 ...
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        c = gouge.read_calibration(path)
        r = np.asarray(c["residuals"], dtype=float)
        n_mu, n_h = len(np.asarray(c["data"]["mu"])), len(np.asarray(c["data"]["dilation"]))
        law = gouge.text(c.attrs["law"]) if "law" in c.attrs else "constant (before the laws)"
        early = np.asarray(c["data"]["mu_strain"], dtype=float) <= 0.2
        peak = float(np.mean(r[:n_mu][early])) if early.any() else float("nan")
        print(f"{path}: law {law}, RMS z of mu* {rms(r[:n_mu]):.2f}, of h {rms(r[n_mu:n_mu + n_h]):.2f}, "
              f"of the profiles {rms(r[n_mu + n_h:]):.2f}, Birge {float(c.attrs['birge_ratio']):.2f}, "
              f"mean z of mu* over gamma <= 0.2 {peak:+.2f}")


if __name__ == "__main__":
    main()
