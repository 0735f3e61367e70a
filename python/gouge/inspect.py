"""Every object of an HDF5 file, Gouge's or not (no format is checked): for the checks
that look at a whole file whatever its kind -- a NaN or Inf anywhere, two files bit for
bit -- where the readers of files.py give one kind of file by its role.
"""
from __future__ import annotations

import os
from typing import Dict, Iterator, Optional, Tuple

import h5py
import numpy as np

from .files import FormatError


def _array(dataset: h5py.Dataset) -> np.ndarray:
    """The dataset as an array of its stored type: h5py gives a scalar string as bytes,
    whose numpy type would no longer say whether it was stored fixed or variable length."""
    data = dataset[()]
    if isinstance(data, np.ndarray) or dataset.shape is None:  # None: a null dataspace
        return np.asarray(data)
    return np.array(data, dtype=dataset.dtype)


def _walk(group: h5py.Group, path: str):
    for key in sorted(group):
        # Only the file's own objects: a soft or external link names one elsewhere (or none).
        if not isinstance(group.get(key, getlink=True), h5py.HardLink):
            continue
        member, name = group[key], f"{path.rstrip('/')}/{key}"
        if isinstance(member, h5py.Group):
            yield name, None, dict(member.attrs.items())
            yield from _walk(member, name)
        else:
            yield name, _array(member), dict(member.attrs.items())


def walk(path) -> Iterator[Tuple[str, Optional[np.ndarray], Dict[str, object]]]:
    """(name, value, attributes) of every group and dataset, the root ('/') first, then
    depth first, members in name order; names like '/timeseries/mu_eff'. value is the
    dataset's array (None for a group), read as it is reached; attributes are as stored
    (bytes not decoded: a bit-for-bit comparison must see them so). An absent or
    unreadable file raises FormatError."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FormatError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise FormatError(f"{path}: cannot be read as HDF5 ({e})") from None
    with f:
        yield "/", None, dict(f.attrs.items())
        yield from _walk(f, "/")
