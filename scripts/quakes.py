"""The quake catalogue of a DEM run: the abrupt drops of mu*(t) the paper calls quakes,
each with its size, duration, and the compaction, heat and acoustic emission with it.

A drop starts at a sample where mu* falls and lasts while it keeps falling; a rise
smaller than `tolerance` (a fraction of mu_s) does not end it, so that sampling noise
does not cut one quake into several. It is a quake when its size, relative to the
critical-state mean mu_s, reaches `threshold`.
"""
import numpy as np

FIELDS = ("start", "end", "start_strain", "size", "relative_size", "duration", "duration_strain",
          "compaction", "heat", "peak_emission")


def catalogue(time, strain, mu, void_ratio, heat, emission, mu_s, threshold=0.05, tolerance=0.005):
    """Quakes of one series (arrays over the critical state). Returns a list of dicts:
    size = mu*(start) - mu*(end); compaction = e(start) - e(end) (positive: the layer
    compacted); heat = h(end) - h(start); peak_emission = max AE over the drop."""
    mu = np.asarray(mu, dtype=float)
    n = len(mu)
    scale = abs(mu_s) if mu_s != 0 else 1.0
    quakes = []
    i = 0
    while i < n - 1:
        if mu[i + 1] >= mu[i]:
            i += 1
            continue
        start, j, lowest = i, i + 1, i + 1
        while j + 1 < n and mu[j + 1] < mu[lowest] + tolerance * scale:
            j += 1
            if mu[j] < mu[lowest]:
                lowest = j
        end = lowest
        size = mu[start] - mu[end]
        if size >= threshold * scale:
            quakes.append({
                "start": start,
                "end": end,
                "start_strain": float(strain[start]),
                "size": float(size),
                "relative_size": float(size / scale),
                "duration": float(time[end] - time[start]),
                "duration_strain": float(strain[end] - strain[start]),
                "compaction": float(void_ratio[start] - void_ratio[end]),
                "heat": float(heat[end] - heat[start]),
                "peak_emission": float(np.max(emission[start:end + 1])),
            })
        i = end
    return quakes


def from_run(run, threshold=0.05, tolerance=0.005):
    """The catalogue of a run (gouge.Run, of gouge.read_run) over its critical state, and
    the critical-state series it came from."""
    summary = run["summary"].attrs
    start = summary.get("critical_state_start_strain", 0.0)
    keep = run.series("shear_strain") >= start  # series(): the shear stage's rows
    series = {k: run.series(k)[keep] for k in ("time", "shear_strain", "mu_eff", "void_ratio", "heat",
                                                "acoustic_emission")}
    mu_s = float(summary.get("mu_s", np.mean(series["mu_eff"]) if keep.any() else 1.0))
    quakes = catalogue(series["time"], series["shear_strain"], series["mu_eff"], series["void_ratio"],
                       series["heat"], series["acoustic_emission"], mu_s, threshold, tolerance)
    return quakes, series
