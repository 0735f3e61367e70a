"""Gouge's files from Python: readers of run.h5, fields.h5, fe.h5, calibration.h5,
compare.h5 and a sweep's summary.h5 (numpy arrays in named records, formats and versions
checked), the named stages of a run, gouge.run() for the command line, and gouge.walk()
over every object of any HDF5 file (for whole-file checks: NaN anywhere, bit for bit),
and gouge.block_average, the error of a correlated series as the C++ computes it.

    import sys; sys.path.insert(0, "python")   # or PYTHONPATH=python
    import gouge
    run = gouge.read_run("output/quick/run.h5")
    mu = run.series("mu_eff")                   # the shear stage's μ*(t)
    fields = gouge.read_fields("output/quick/fields.h5")
    fields["profile/velocity_x"]
"""
from .cli import CommandError, run
from .files import (FORMATS, Fields, FormatError, Group, Run, Stage, read, read_calibration, read_compare, read_fe,
                    read_fields, read_run, read_sweep, text)
from .inspect import walk
from .stats import block_average

__all__ = ["block_average", "CommandError", "FORMATS", "Fields", "FormatError", "Group", "Run", "Stage", "read", "read_calibration",
           "read_compare", "read_fe", "read_fields", "read_run", "read_sweep", "run", "text", "walk"]
