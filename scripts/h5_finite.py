"""The NaN and Inf in an HDF5 file: every floating-point dataset and attribute, compound
fields included. Used by scripts/stability_matrix.py and tests/fuzz/fuzz.py."""
import h5py
import numpy as np


def non_finite(path):
    """(names holding a NaN, names holding an Inf), each like '/timeseries/x' or '/@h0'."""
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

    with h5py.File(path, "r") as f:
        for key, value in f.attrs.items():
            check("/@" + key, value)

        def visit(name, obj):
            for key, value in obj.attrs.items():
                check("/" + name + "@" + key, value)
            if isinstance(obj, h5py.Dataset):
                check("/" + name, obj[()])

        f.visititems(visit)
    return nan, inf
