"""gouge.run: the command line from Python, returning the opened result."""
from __future__ import annotations

import os
import shutil
import subprocess
from typing import Optional, Sequence

from . import files

# What each command writes into its --output folder, and the reader of it.
RESULTS = {
    "dem": ("run.h5", files.read_run),
    "cg": ("fields.h5", files.read_fields),
    "fe": ("fe.h5", files.read_fe),
    "calibrate": ("calibration.h5", files.read_calibration),
    "compare": ("compare.h5", files.read_compare),
    "sweep": ("summary.h5", files.read_sweep),
}


class CommandError(RuntimeError):
    """A gouge command that exited with an error; `returncode` and `stderr` say which."""

    def __init__(self, command, returncode, stderr):
        super().__init__(f"gouge {command} exited with {returncode}: {stderr.strip().splitlines()[-1] if stderr.strip() else ''}")
        self.returncode, self.stderr = returncode, stderr


def executable(gouge: Optional[str] = None) -> str:
    """The gouge binary: the argument, $GOUGE, build/apps/gouge of this checkout, or PATH."""
    here = os.path.join(os.path.dirname(__file__), "..", "..", "build", "apps", "gouge")
    for candidate in (gouge, os.environ.get("GOUGE"), here, shutil.which("gouge")):
        if candidate and os.access(candidate, os.X_OK):
            return os.path.abspath(candidate)
    raise FileNotFoundError("no gouge executable: pass gouge=..., set $GOUGE, or build the project (scripts/build.sh)")


def run(command: str, *args: str, output: str, gouge: Optional[str] = None, quiet: bool = True,
        accept: Sequence[int] = (0,)):
    """Runs `gouge COMMAND ARGS... --output OUTPUT` and returns its result file, opened.

    A non-zero exit not in `accept` raises CommandError (exit 3, a failed fit or an
    unstable run, still writes its file: pass accept=(0, 3) to open it)."""
    if command not in RESULTS:
        raise ValueError(f"gouge.run: command '{command}': one of {', '.join(RESULTS)}")
    argv = [executable(gouge), command, *args, "--output", os.fspath(output)]
    done = subprocess.run(argv, capture_output=quiet, text=True)
    if done.returncode not in accept:
        raise CommandError(command, done.returncode, done.stderr or "")
    name, reader = RESULTS[command]
    return reader(os.path.join(output, name))
