#!/usr/bin/env bash
# scripts/reproduce_paper.sh --quick on a reduced cell: every figure is written, and the
# table's numbers lie on the side of mu_s = mu that the paper documents (rotating disks
# below it at large mu, non-rotating disks above it at mu = 0.5 and 1, both above it as
# mu -> 0).
# usage: paper_quick_test.sh GOUGE SOURCE_DIR
set -euo pipefail
gouge=$1 source=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
bash "$source/scripts/reproduce_paper.sh" --quick --no-setup --gouge "$gouge" --output "$dir/paper" \
  --set 'Cell/Number of disks=150' --set 'Cell/Cell length=24' --set 'Protocol/Compression time=300' \
  --set 'Protocol/Relaxation maximum time=1500' --set 'Protocol/Shear strain=1' > "$dir/log" 2>&1 || fail "reproduce_paper.sh: $(tail -20 "$dir/log")"
for f in test mu_mu modes_mu dfield slid_roll quakes quake_event; do
  [ -s "$dir/paper/$f.png" ] || fail "no $f.png: $(tail -20 "$dir/log")"
done
[ -s "$dir/paper/reproduction.md" ] || fail "no reproduction.md"
/usr/bin/python3 - "$dir/paper/mu_mu.csv" <<'PY' || fail "mu_s on the wrong side of mu: $(cat "$dir/paper/mu_mu.csv")"
import csv, sys
rows = {(r["rotation"], float(r["mu"])): float(r["mean"]) for r in csv.DictReader(open(sys.argv[1])) if r["quantity"] == "mu_s"}
sides = [("True", 8, "<"), ("True", 2, "<"), ("False", 0.5, ">"), ("False", 1, ">"), ("True", 1e-4, ">"), ("False", 1e-4, ">")]
bad = [(r, mu, s, rows.get((r, mu))) for r, mu, s in sides
       if (r, mu) not in rows or (rows[(r, mu)] < mu) != (s == "<")]
print("wrong side:", bad) if bad else None
sys.exit(1 if bad else 0)
PY
grep -q "| what the paper states | paper | Gouge | agrees |" "$dir/paper/reproduction.md" || fail "no comparison table"
# The two modes exclude each other, refused before any run.
code=0
bash "$source/scripts/reproduce_paper.sh" --quick --converged --no-setup --gouge "$gouge" --output "$dir/both" \
  > "$dir/both.log" 2>&1 || code=$?
[ "$code" = 2 ] && grep -q "exclude each other" "$dir/both.log" && [ ! -e "$dir/both" ] \
  || fail "--quick --converged: exit $code, $(cat "$dir/both.log")"
echo "2 passed, 0 failed"
