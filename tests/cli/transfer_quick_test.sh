#!/usr/bin/env bash
# scripts/transfer_test.sh on small cells (200 disks, L = 30, shear strain 0.5, no profile
# likelihood, the constant law alone: the law choice is LawChoice's and cli_calibrate_test's
# to test): every DEM run ends at rest with its probe, the tall cell has twice the gap
# and the dense one less, each predicted FE layer stands under p0 at its DEM cell's gap at
# the shear's start (the pressure step's offset removed, end to end), and the table holds
# its five comparisons.
# usage: transfer_quick_test.sh GOUGE SOURCE_DIR
set -euo pipefail
gouge=$1 source=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
bash "$source/scripts/transfer_test.sh" --no-setup --gouge "$gouge" --output "$dir/t" --disks 200 --length 30 \
  --strain 0.5 --profile-points 0 --law constant > "$dir/log" 2>&1 || fail "transfer_test.sh: $(tail -20 "$dir/log")"
# Five rows: each a comparison, or (for a calibration that is a failed fit, exit 3) the
# reason it has no model; the quick cell's own fit must succeed, the others predict with it.
[ "$(grep -c '^| .*(predicted)\|^| .*(calibrated on itself)' "$dir/t/transfer.md")" = 5 ] ||
  fail "transfer.md lacks its five rows: $(cat "$dir/t/transfer.md")"
[ -f "$dir/t/cmp_quick/compare.h5" ] && [ -f "$dir/t/cmp_tall/compare.h5" ] && [ -f "$dir/t/cmp_dense_peak/compare.h5" ] ||
  fail "the quick cell's predictions are missing: $(cat "$dir/t/transfer.md")"
[ -f "$dir/t/cmp_dense_self_peak/compare.h5" ] || grep -q '^| dense .*(calibrated on itself) | – | no model: ' "$dir/t/transfer.md" ||
  fail "the dense cell has neither its comparison nor the reason for its failed fit: $(cat "$dir/t/transfer.md")"
/usr/bin/python3 - "$dir/t" <<'PY' || fail "$(cat "$dir/t/transfer.md")"
import csv, os, sys
import h5py
out = sys.argv[1]
rows = {(r["case"], r["quantity"]): r for r in csv.DictReader(open(os.path.join(out, "transfer.csv")))}
dem = lambda case, q: float(rows[(case, q)]["dem"])
bad = []
for run in ("quick", "tall", "dense"):
    if dem(run, "relaxed") != 1 or not dem(run, "G") > 0:
        bad.append(f"{run}: relaxed {dem(run, 'relaxed')}, G {dem(run, 'G')}")
ratio = dem("tall", "gap0") / dem("quick", "gap0")
if not 1.8 < ratio < 2.2:
    bad.append(f"tall/quick gap {ratio}")
if not dem("dense", "gap0") < 0.99 * dem("quick", "gap0"):
    bad.append(f"dense gap {dem('dense', 'gap0')} not below the quick cell's {dem('quick', 'gap0')}")
for cmp, run in (("cmp_quick", "quick"), ("cmp_tall", "tall"), ("cmp_dense_peak", "dense")):
    fe_gap = float(h5py.File(os.path.join(out, cmp, "compare.h5"), "r").attrs["fe_gap"])
    if abs(fe_gap - dem(run, "gap0")) > 1e-3 * dem(run, "gap0"):
        bad.append(f"{cmp}: FE layer under p0 {fe_gap}, DEM gap at the shear's start {dem(run, 'gap0')}")
print("\n".join(bad)) if bad else None
sys.exit(1 if bad else 0)
PY
echo "1 passed, 0 failed"
