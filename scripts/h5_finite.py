"""The NaN and Inf in an HDF5 file: every floating-point dataset and attribute, compound
fields included. Used by scripts/stability_matrix.py and tests/fuzz/fuzz.py."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def non_finite(path):
    """(names holding a NaN, names holding an Inf), each like '/timeseries/x' or '/@h0'.
    Any HDF5 file (a run's output of any kind, or one a fuzz case wrote); an absent or
    unreadable one raises gouge.FormatError."""
    nan, inf = [], []

    def check(name, value):
        a = np.asarray(value)
        if a.dtype.names:  # compound
            for field in a.dtype.names:
                check(name + "." + field, a[field])
            return
        if a.dtype.kind not in "fc":
            return
        if np.isnan(a).any():
            nan.append(name)
        if np.isinf(a).any():
            inf.append(name)

    for name, value, attrs in gouge.walk(path):
        for key, attribute in attrs.items():
            check(name + "@" + key, attribute)  # the root's: '/@key'
        if value is not None:
            check(name, value)
    return nan, inf
