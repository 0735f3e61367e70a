#!/usr/bin/env python3
"""The spectrum of the top plate's normal force in the shear stage of a run, to choose
the interval k of the in-run fields (docs/homogenization.md, "In-run fields").

    /usr/bin/python3 scripts/plate_spectrum.py RUN.h5 [--from-strain S] [--interval K ...]

The run should sample the plate finely ('Output/Samples per unit strain' large, so that a
sample interval is well below the ringing period: each sample is the mean force over its
interval). Prints the period of the spectrum's peak (Welch periodogram of the detrended
series), the autocorrelation time, and for each K the error of the plate force's time
average sampled every K steps, relative to its average over every step: aliasing shows
as an error that does not shrink with the sample count.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--from-strain", type=float, default=0.2, help="start of the stationary part [0.2]")
    ap.add_argument("--interval", type=int, nargs="*", default=[50, 100, 200, 500, 1000, 2000, 5000, 36000],
                    help="sample intervals K in steps to test")
    a = ap.parse_args()
    try:
        run = gouge.read_run(a.run)
    except gouge.FormatError as e:
        sys.exit(f"plate_spectrum: {e}")
    t, strain, fn = (run.series(k, gouge.Stage.SHEAR) for k in ("time", "shear_strain", "force_normal"))
    params = gouge.text(run.attrs["parameters"])

    def entry(name):
        for line in params.splitlines():
            if line.strip().startswith("set " + name):
                return float(line.split("=")[1].split("#")[0])
        sys.exit("plate_spectrum: no entry '%s' in the run's parameters" % name)

    dt, length, pressure = entry("Time step"), entry("Cell length"), entry("Pressure")
    sel = strain >= a.from_strain
    t, fn = t[sel], fn[sel] / (pressure * length)
    if len(t) < 64:
        sys.exit("plate_spectrum: fewer than 64 shear samples after strain %g" % a.from_strain)
    h = np.median(np.diff(t))
    x = fn - fn.mean()
    # Welch: segments of 1/8 of the series, Hann window, half overlap.
    n = 1 << int(np.log2(len(x) / 8))
    win = np.hanning(n)
    segs = [x[i:i + n] * win for i in range(0, len(x) - n + 1, n // 2)]
    psd = np.mean([np.abs(np.fft.rfft(s)) ** 2 for s in segs], axis=0)
    freq = np.fft.rfftfreq(n, h)
    band = freq > 2.0 / (n * h)  # above the slowest resolved frequencies (drifts, stick-slip)
    peak = freq[band][np.argmax(psd[band])]
    ac = np.correlate(x, x, "full")[len(x) - 1:] / (x.var() * len(x))
    first_zero = np.argmax(ac < 0) * h
    print("samples %d every %.4g time units (%.1f steps); F_n/(p0 L): mean %.4f, std %.4f" %
          (len(x), h, h / dt, fn.mean(), fn.std()))
    print("spectral peak: period %.4g time units = %.0f steps (frequency %.4g)" % (1 / peak, 1 / peak / dt, peak))
    print("autocorrelation: first zero at %.4g time units; lag-1 %.3f" % (first_zero, ac[1]))
    top = np.argsort(psd[band])[::-1][:5]
    print("five largest peaks (period in time units): " + ", ".join("%.4g" % (1 / freq[band][k]) for k in top))
    print("K (steps)  samples  mean F_n/(p0 L) sampled every K   error vs every step")
    for k in a.interval:
        stride = max(1, int(round(k * dt / h)))
        sub = fn[::stride]
        print("%9d  %7d  %.4f   %+.4f" % (k, len(sub), sub.mean(), sub.mean() - fn.mean()))


if __name__ == "__main__":
    main()
