"""Readers of the files Gouge writes (docs/data-format*.md), for numpy and h5py.

Each reader checks the file's format and version and the members its kind must hold,
and raises FormatError naming the role, the path and what is missing; it returns the
whole file as numpy arrays in named records (Group: `.attrs`, `.datasets`, `.groups`,
attribute and item access). Stages of run.h5's time series are named (Stage), never a
literal number.
"""
from __future__ import annotations

import enum
import os
from dataclasses import dataclass, field
from typing import Dict, Optional

import h5py
import numpy as np


class FormatError(ValueError):
    """A file that is not the Gouge file its role asks for, or does not hold together."""


class Stage(enum.IntEnum):
    """The stages of a DEM run, as run.h5's /timeseries/stage holds them (dem/protocol.hpp)."""

    COMPRESSION = 0
    RELAXATION = 1
    SHEAR = 2
    FINISHED = 3
    PROBE = 4


# The root `format` attribute each kind of file carries (and fe.h5's `version`).
FORMATS = {
    "run": "gouge-dem-run 1",
    "checkpoint": "gouge-dem-checkpoint 1",
    "fields": "gouge-cg-fields 1",
    "calibration": "gouge-calibration 1",
    "compare": "gouge-compare 1",
    "sweep": "gouge-sweep-summary 1",
    "fe": "gouge-fe",
}
FE_VERSION = 1

# The members each kind must hold (groups end in '/'): what a reader needs to be of use.
REQUIRED = {
    "run": ["timeseries/", "timeseries/stage", "timeseries/shear_strain", "timeseries/mu_eff", "summary/"],
    "fields": ["profile/", "profile/y"],
    "fe": ["load_steps/", "load_steps/top_displacement_x", "load_steps/force_x", "profiles/", "profiles/y"],
    "calibration": ["parameters/", "data/", "model/"],
    "compare": ["profile/", "strain_curves/"],
    "sweep": [],
    "checkpoint": [],
}


def text(value) -> str:
    """An HDF5 string attribute as str (h5py gives bytes for fixed-length strings)."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.dtype.kind in "SO" and v.shape == ():
        return text(v[()])
    return v


@dataclass
class Group:
    """One HDF5 group read whole: its attributes, datasets (numpy arrays) and subgroups."""

    name: str
    attrs: Dict[str, object] = field(default_factory=dict)
    datasets: Dict[str, np.ndarray] = field(default_factory=dict)
    groups: Dict[str, "Group"] = field(default_factory=dict)

    def __getitem__(self, key: str):
        head, _, rest = key.partition("/")
        if rest:
            return self.groups[head][rest]
        if head in self.datasets:
            return self.datasets[head]
        if head in self.groups:
            return self.groups[head]
        raise KeyError(f"{self.name or '/'}: no member '{key}'")

    def __getattr__(self, key: str):
        if key.startswith("_") or key in ("name", "attrs", "datasets", "groups"):
            raise AttributeError(key)
        try:
            return self[key]
        except KeyError as e:
            raise AttributeError(str(e)) from None

    def __contains__(self, key: str) -> bool:
        try:
            self[key]
            return True
        except KeyError:
            return False

    def keys(self):
        return list(self.datasets) + list(self.groups)


def _attrs(obj) -> Dict[str, object]:
    return {k: _value(v) for k, v in obj.attrs.items()}


def _read_group(g: h5py.Group, name: str, lazy=()) -> Group:
    """The group whole, except the groups named in `lazy` (paths from the root), which are
    read without their members' members: each member's name and attributes only (a
    snapshot's step, strain and stage, to choose one by; Run.snapshot reads it on demand)."""
    out = Group(name, _attrs(g))
    for key, member in g.items():
        path = f"{name}/{key}".lstrip("/")
        if isinstance(member, h5py.Group) and path in lazy:
            out.groups[key] = Group(path, _attrs(member),
                                    groups={k: Group(f"{path}/{k}", _attrs(member[k])) for k in member})
        elif isinstance(member, h5py.Group):
            out.groups[key] = _read_group(member, path, lazy)
        else:
            data = member[()]
            out.datasets[key] = text(data) if isinstance(data, bytes) else np.asarray(data)
    return out


def _open(path, kind: str, role: str, lazy=()) -> Group:
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FormatError(f"{role} {path}: no such file")
    try:
        with h5py.File(path, "r") as f:
            root = _read_group(f, "", lazy)
    except OSError as e:
        raise FormatError(f"{role} {path}: cannot be read as HDF5 ({e})") from None
    expected = FORMATS[kind]
    found = text(root.attrs.get("format", ""))
    if found != expected:
        raise FormatError(f"{role} {path}: format is '{found}', expected '{expected}'"
                          + (" (no 'format' attribute: not a Gouge file, or one older than it)" if not found else ""))
    if kind == "fe" and root.attrs.get("version") != FE_VERSION:
        raise FormatError(f"{role} {path}: version is {root.attrs.get('version')}, expected {FE_VERSION}")
    for member in REQUIRED[kind]:
        if member.rstrip("/") not in root:
            raise FormatError(f"{role} {path}: lacks {'group' if member.endswith('/') else 'dataset'} "
                              f"/{member.rstrip('/')}, which a {expected} file holds")
    return root


class _Snapshots:
    """Files whose /snapshots are read on demand, one at a time (they can be most of the
    file: a cg window of 50 snapshots of every field on a 159 x 189 grid is 600 MB)."""

    path: str = ""

    def snapshot_names(self):
        return sorted(self.groups["snapshots"].groups) if "snapshots" in self.groups else []

    def snapshot_attrs(self):
        """Each snapshot's attributes (step, time, shear_strain, stage), in the order of
        snapshot_names(): read with the file, to choose snapshots without reading them."""
        return [self.groups["snapshots"].groups[n].attrs for n in self.snapshot_names()]

    def snapshot(self, index: int) -> Group:
        """The index-th snapshot's group, read from the file now."""
        names = self.snapshot_names()
        if not -len(names) <= index < len(names):
            raise IndexError(f"{self.path}: snapshot {index} of {len(names)}")
        with h5py.File(self.path, "r") as f:
            return _read_group(f["snapshots/" + names[index]], "snapshots/" + names[index])


class Run(_Snapshots, Group):
    """run.h5: the time series by name, the stage of each row, snapshots (particles/,
    contacts/, attributes step, time, shear_strain, stage), summary, probe."""

    @property
    def run_id(self) -> str:
        return text(self.attrs.get("run_id", ""))

    @property
    def status(self) -> str:
        return text(self.groups["summary"].attrs.get("status", ""))

    @property
    def probe(self) -> Optional[Dict[str, object]]:
        return self.groups["probe"].attrs if "probe" in self.groups else None

    def rows(self, stage: Stage) -> np.ndarray:
        """The time-series rows of a stage (a boolean mask)."""
        return self["timeseries/stage"] == int(Stage(stage))

    def series(self, name: str, stage: Optional[Stage] = Stage.SHEAR) -> np.ndarray:
        """One time series, over one stage (the shear by default; None: every row)."""
        values = self["timeseries/" + name]
        return values if stage is None else values[self.rows(stage)]



def read_run(path) -> Run:
    """A DEM run file (docs/data-format.md, "run.h5"); snapshots are read on demand."""
    g = _open(path, "run", "RUN.h5", lazy=("snapshots",))
    # One entry per sample in every series: series() indexes each with the stage's rows.
    rows = len(g["timeseries/stage"])
    for name, values in g["timeseries"].datasets.items():
        if values.shape[:1] != (rows,):
            raise FormatError(f"RUN.h5 {os.fspath(path)}: /timeseries/{name} has extents {values.shape}, "
                              f"expected {rows} rows (one per sample of /timeseries/stage)")
    run = Run(g.name, g.attrs, g.datasets, g.groups)
    run.path = os.fspath(path)
    return run


class Fields(_Snapshots, Group):
    """fields.h5: grid/, window/, mean/, profile/, profile_error/; snapshots on demand."""


def read_fields(path) -> Fields:
    """Coarse-grained fields, of `gouge cg` or the in-run fields (docs/data-format-cg.md)."""
    g = _open(path, "fields", "FIELDS.h5", lazy=("snapshots",))
    fields = Fields(g.name, g.attrs, g.datasets, g.groups)
    fields.path = os.fspath(path)
    return fields


def read_fe(path) -> Group:
    """An FE run of `gouge fe` (docs/data-format-fe.md)."""
    return _open(path, "fe", "FE.h5")


def read_calibration(path) -> Group:
    """A calibration of `gouge calibrate` (docs/data-format-calibration.md)."""
    return _open(path, "calibration", "CALIBRATION.h5")


def read_compare(path) -> Group:
    """A comparison of `gouge compare` (docs/data-format-compare.md)."""
    return _open(path, "compare", "COMPARE.h5")


def read_sweep(path) -> Group:
    """A sweep's summary.h5 of `gouge sweep` (docs/data-format.md)."""
    return _open(path, "sweep", "SUMMARY.h5")


READERS = {"run": read_run, "fields": read_fields, "fe": read_fe, "calibration": read_calibration,
           "compare": read_compare, "sweep": read_sweep}


def read(path) -> Group:
    """Any Gouge file, by its `format` attribute."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FormatError(f"{path}: no such file")
    try:
        with h5py.File(path, "r") as f:
            found = text(f.attrs.get("format", ""))
    except OSError as e:
        raise FormatError(f"{path}: cannot be read as HDF5 ({e})") from None
    for kind, fmt in FORMATS.items():
        if found == fmt and kind in READERS:
            return READERS[kind](path)
    # A checkpoint is Gouge's too, but only `gouge dem --resume` reads it.
    readable = sorted(FORMATS[kind] for kind in READERS)
    raise FormatError(f"{path}: format '{found}' is none of those read here: {', '.join(readable)}")
