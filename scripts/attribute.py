#!/usr/bin/python3
"""Prints one attribute of a Gouge file, read through python/gouge (its format checked),
for the shell scripts: a run's status, a calibration's failures.

    /usr/bin/python3 scripts/attribute.py FILE [GROUP]@NAME
    e.g. attribute.py run.h5 /summary@status    attribute.py calibration.h5 @failures

Strings print as text, numbers as Python prints them. A file that is not a Gouge file,
or lacks the attribute, prints nothing on stdout and exits 1 with the reason on stderr.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def attribute(path, where):
    """The attribute '[GROUP]@NAME' of the Gouge file at path."""
    group, at, name = where.rpartition("@")
    if not at or not name:
        raise KeyError(f"'{where}' is not [GROUP]@NAME")
    root = gouge.read(path)
    try:
        owner = root[group.strip("/")] if group.strip("/") else root
    except KeyError:
        owner = None
    if not isinstance(owner, gouge.Group) or name not in owner.attrs:
        raise KeyError(f"{path}: no attribute {group or '/'}@{name}")
    return owner.attrs[name]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    try:
        value = attribute(sys.argv[1], sys.argv[2])
    except (gouge.FormatError, KeyError) as e:
        sys.exit(f"attribute.py: {e.args[0] if isinstance(e, KeyError) else e}")
    print(gouge.text(value))


if __name__ == "__main__":
    main()
