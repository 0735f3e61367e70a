#!/usr/bin/python3
"""scripts/transfer_table.py scene on a synthetic calibration and run: the predicted
cell's unloaded height is h / (1 - p0 / M) with M = 2G(1 - nu)/(1 - 2 nu) of the
calibrated material (computed here, while the script scales the calibration's Height by
the gaps' ratio), its top displacement the target's strain times h, its cells grow with
the height, and every other entry is the calibration's. peak-window finds a built peak.

usage: test_transfer_table.py SOURCE_DIR
"""
import contextlib
import io
import math
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "scripts"))
sys.path.insert(0, os.path.join(sys.argv[1], "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import gouge  # noqa: E402
import transfer_table  # noqa: E402


def run_file(path, **series):
    """A run.h5 of the given time series, with what the reader asks of one (its format,
    /summary, the stage, strain and mu* series)."""
    with h5py.File(path, "w") as f:
        f.attrs["format"] = gouge.FORMATS["run"]
        f.create_group("summary")
        ts = f.create_group("timeseries")
        rows = len(series["stage"])
        series.setdefault("mu_eff", np.zeros(rows))
        for name, values in series.items():
            ts[name] = values

CALIBRATED = """# The DEM's cell with the material calibrated by `gouge calibrate` (calibration.h5).
# Run: gouge fe calibrated.prm --output DIR
subsection Geometry
  set Length            = 40
  set Height            = 47.1
  set Cells x           = 2
  set Cells y           = 33
end
subsection Loading
  set Normal pressure        = 0.001
  set Final top displacement = 93.9
  set Load steps             = 50
end
subsection Material
  set Shear modulus    = 0.04
  set Poisson ratio    = 0.4
  set Coupling modulus = 0.04
  set Internal length  = 0.5
end
"""

with tempfile.TemporaryDirectory() as d:
    cal = os.path.join(d, "calibration")
    os.makedirs(cal)
    with open(os.path.join(cal, "calibrated.prm"), "w") as f:
        f.write(CALIBRATED)
    M = 2 * 0.04 * (1 - 0.4) / (1 - 2 * 0.4)
    with h5py.File(os.path.join(cal, "calibration.h5"), "w") as f:
        f.attrs["format"] = gouge.FORMATS["calibration"]
        f.create_group("parameters")
        f.create_group("model")
        f.create_group("data").attrs["initial_gap"] = 47.1 * (1 - 0.001 / M)  # the gap of Height 47.1
    run = os.path.join(d, "run.h5")
    gap0, strain = 90.5, 1.75
    stage = [gouge.Stage.COMPRESSION, gouge.Stage.RELAXATION] + [gouge.Stage.SHEAR] * 3
    run_file(run, stage=np.array(stage, dtype=np.int64), plate_bottom_y=np.zeros(5),
             plate_top_y=np.array([120.0, 95.0, gap0, gap0 + 0.3, gap0 + 0.1]),
             shear_strain=np.array([0.0, 0.0, 0.0, 1.0, strain]))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        transfer_table.scene(cal, run)
    text = out.getvalue()
    height = gap0 / (1 - 0.001 / M)
    got = float(transfer_table.prm_value(text, "Height"))
    check(abs(got - height) < 1e-6 * height, f"Height {got} is the unloaded height of the gap {gap0}: {height:.8g}")
    disp = float(transfer_table.prm_value(text, "Final top displacement"))
    check(abs(disp - strain * gap0) < 1e-6, f"top displacement {disp} = strain x gap {strain * gap0}")
    cells = int(transfer_table.prm_value(text, "Cells y"))
    check(cells == math.ceil(33 * height / 47.1), f"Cells y {cells} keeps the nodal spacing")
    check(transfer_table.prm_value(text, "Internal length") == "0.5" and transfer_table.prm_value(text, "Length") == "40",
          "the material and the length are the calibration's")

    # A peak of mu* at strain 0.31 (the bin [0.30, 0.32]) on a flat 0.3.
    peaked = os.path.join(d, "peaked.h5")
    g = np.arange(0, 1, 0.001)
    run_file(peaked, stage=np.full(g.size, int(gouge.Stage.SHEAR)), shear_strain=g,
             mu_eff=0.3 + 0.1 * ((g >= 0.30) & (g < 0.32)))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        transfer_table.peak_window(peaked)
    check(out.getvalue().strip() == "0.2100:0.4100", f"peak window {out.getvalue().strip()} around 0.31")

finish()
