"""One way the study scripts write their result tables: a `# made by:` line with the
command, then the rows as CSV, written beside the target and renamed over it once closed
(a failed write raises and leaves the old table)."""
import csv
import os
from pathlib import Path


def write_csv(path, rows, made_by, digits=None):
    """Rows (dicts; the columns are the union of their keys, in first-seen order) to `path`;
    floats with `digits` significant digits when given, else as Python prints them."""
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    with open(tmp, "w", newline="") as f:
        f.write(f"# made by: {made_by}\n")
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.{digits}g}" if digits and isinstance(v, float) else v) for k, v in r.items()})
    os.replace(tmp, out)
