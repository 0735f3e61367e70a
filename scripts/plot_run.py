#!/usr/bin/python3
"""Plots of a DEM run (run.h5): the paper's Fig. "test" -- mu*(t), e(t), h(t)/h0 and
AE(t)/a0 against t/t_c over the shear stage -- and a panel of the preparation.

usage: plot_run.py RUN.h5 [OUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + "_timeseries.png"
    try:
        run = gouge.read_run(path)
    except gouge.FormatError as e:
        sys.exit(f"plot_run.py: {e}")
    data = run["timeseries"].datasets
    t_c, h0, a0 = (run["timeseries"].attrs[k] for k in ("t_c", "h0", "a0"))
    summary = run["summary"].attrs
    shear = run.rows(gouge.Stage.SHEAR)
    if shear.sum() < 2:
        sys.exit(f"{path}: no shear stage to plot yet")
    t = data["time"][shear]
    t = (t - t[0]) / t_c
    heat = data["heat"][shear] - data["heat"][shear][0]

    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    axes[0].plot(t, data["mu_eff"][shear], lw=0.6)
    if summary.get("critical_state_samples", 0) > 0:
        mu_s, err = summary["mu_s"], summary["mu_s_err"]
        axes[0].axhline(mu_s, color="k", ls="--", lw=0.8, label=f"$\\mu_s$ = {mu_s:.3f} ± {err:.3f}")
        start = summary["critical_state_start_strain"]
        strain = data["shear_strain"][shear]
        axes[0].axvline(t[np.searchsorted(strain, start)], color="gray", lw=0.8, label="critical state from")
        axes[0].legend(loc="lower right", fontsize=8)
    axes[0].set_ylabel(r"$\mu^* = F_t/F_n$")
    axes[1].plot(t, data["void_ratio"][shear], lw=0.6)
    axes[1].set_ylabel("void ratio e")
    axes[2].plot(t, heat / h0, lw=0.8)
    axes[2].set_ylabel(r"$h/h_0$")
    axes[3].semilogy(t, np.maximum(data["acoustic_emission"][shear] / a0, 1e-30), lw=0.4)
    axes[3].set_ylabel(r"AE $/a_0$")
    axes[3].set_xlabel(r"$t/t_c$")
    fig.suptitle(f"{path}  ({run.status})", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
