"""The statistics of correlated series, as Gouge's C++ computes them (stats/correlated_series.hpp).

block_average is the C++ block_average line for line; tests/scripts/test_python_reader.py
checks it against a run's /summary@mu_s_err.
"""
import math

import numpy as np


def block_average(x, min_blocks=16):
    """(mean, standard error, blocks) of x by Flyvbjerg-Petersen block averaging.

    Blocks of 1, 2, 4, ... samples; the error is the largest estimate among the levels
    with at least min_blocks blocks (conservative plateau), as the DEM's critical state.
    """
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return 0.0, 0.0, 0
    mean = float(np.mean(x))
    error, blocks = 0.0, 0
    level = x
    while len(level) >= max(min_blocks, 2):
        e = float(np.std(level, ddof=1) / math.sqrt(len(level)))
        if e >= error:
            error, blocks = e, len(level)
        n = len(level) // 2
        level = 0.5 * (level[0:2 * n:2] + level[1:2 * n:2])
    return mean, error, blocks
