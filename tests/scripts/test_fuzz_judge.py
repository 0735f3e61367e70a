"""The fuzz tier's verdicts (tests/fuzz/fuzz.py) on a fake gouge that misbehaves in each
of the ways the tier must catch: a signal, a sanitizer report, a hang, an exit code
outside 0..3, exit 1 for a refused input, a NaN or an Inf in a file it wrote; and on
the cases that must pass: exit 2 for a refused input, a NaN where the format allows
it, a corrupted input the case left untouched.
usage: test_fuzz_judge.py SOURCE_DIR"""
import os
import shutil
import stat
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "tests", "fuzz"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fuzz  # noqa: E402
from checks import check, finish  # noqa: E402

work = tempfile.mkdtemp(prefix="gouge_fuzz_judge_")
fake = os.path.join(work, "gouge")
# The fake gouge: its first argument says how to misbehave; the output folder is $2.
with open(fake, "w") as f:
    f.write("""#!/bin/sh
out=$2
mkdir -p "$out"
case $1 in
  segv) kill -SEGV $$ ;;
  asan) echo "==1==ERROR: AddressSanitizer: heap-buffer-overflow" >&2; exit 1 ;;
  ubsan) echo "x.cpp:3:5: runtime error: signed integer overflow" >&2; exit 0 ;;
  hang) sleep 30 ;;
  exit7) exit 7 ;;
  exit1) echo "gouge dem: error: stod" >&2; exit 1 ;;
  exit2) echo "gouge dem: parameter 'Density' = -1: must be > 0" >&2; exit 2 ;;
  write) /usr/bin/python3 -c "import h5py, numpy as np, sys
with h5py.File(sys.argv[1], 'w') as f:
    f['/timeseries/x'] = np.array([1.0, float(sys.argv[2])])
" "$out/$3" "$4"; exit 0 ;;
  touch_none) exit 2 ;;
esac
""")
os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)


def verdict(how, *extra, timeout=5, prepare=None):
    out = os.path.join(work, "%s_%s" % (how, "_".join(extra)))
    os.makedirs(out, exist_ok=True)
    if prepare:
        prepare(out)
    case = fuzz.Case("judge " + how, "test", [how, out] + list(extra), out)
    before = fuzz.h5_states(out)
    rc, _, err, _, timed_out = fuzz.run(fake, case.argv, timeout, dict(os.environ))
    return fuzz.judge(case, rc, err, timed_out, before)


def has(problems, part):
    return any(part in p for p in problems)


check(has(verdict("segv"), "signal 11"), "a segmentation fault is a failure")
check(has(verdict("asan"), "sanitizer"), "an AddressSanitizer report is a failure")
check(has(verdict("ubsan"), "sanitizer"), "a UBSan report is a failure, even with exit 0")
check(has(verdict("hang", timeout=1), "hang"), "a case past its timeout is a hang")
check(has(verdict("exit7"), "exit 7"), "an exit code outside 0..3 is a failure")
check(has(verdict("exit1"), "exit 1 for an input"), "exit 1 for bad input is a failure")
check(verdict("exit2") == [], "exit 2 naming the input passes")
check(has(verdict("write", "run.h5", "nan"), "non-finite in run.h5"), "a NaN in run.h5 is a failure")
check(has(verdict("write", "fields.h5", "inf"), "non-finite in fields.h5"), "an Inf in fields.h5 is a failure")
check(verdict("write", "fields.h5", "nan") == [], "a NaN in fields.h5 (its 'undefined') passes")
check(verdict("write", "run.h5", "2") == [], "a finite run.h5 passes")


def corrupted_input(out):
    with h5py.File(os.path.join(out, "checkpoint.h5"), "w") as f:
        f["x"] = np.array([np.nan])


check(verdict("touch_none", prepare=corrupted_input) == [],
      "a corrupted input the case refused and left as it was is not the case's output")
shutil.rmtree(work, ignore_errors=True)
finish()
