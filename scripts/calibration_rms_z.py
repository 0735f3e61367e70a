#!/usr/bin/python3
"""RMS z of a calibration's weighted residuals by block: mu*(gamma), h(gamma) and the
profiles (calibration.h5 /residuals, in the order of docs/data-format-calibration.md: each
residual divided by its error, the profiles whitened), with the law and the Birge ratio.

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
        print(f"{path}: law {law}, RMS z of mu* {rms(r[:n_mu]):.2f}, of h {rms(r[n_mu:n_mu + n_h]):.2f}, "
              f"of the profiles {rms(r[n_mu + n_h:]):.2f}, Birge {float(c.attrs['birge_ratio']):.2f}")


if __name__ == "__main__":
    main()
