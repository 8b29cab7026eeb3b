#!/usr/bin/env python3
"""Every named value's unit, as the library gives it (ds_*_value_unit and
friends), is the unit its enumerator's doc comment states in brackets in the
public header ("[-]" is "1").  Usage: check-signal-units.py LIBRARY INCLUDE_DIR.
Exit 0 when all agree, 1 with the differences listed."""
import ctypes
import pathlib
import re
import sys

lib = ctypes.CDLL(sys.argv[1])
inc = pathlib.Path(sys.argv[2])
# enumerator prefix -> the function giving its unit
KINDS = {
    "DS_EV_": "ds_engine_value_unit",
    "DS_EC_": "ds_engine_cycle_unit",
    "DS_CV_": "ds_cylinder_value_unit",
    "DS_CYCLE_": "ds_cycle_quantity_unit",
    "DS_MV_": "ds_manifold_value_unit",
    "DS_TV_": "ds_turbocharger_value_unit",
    "DS_WV_": "ds_wastegate_value_unit",
}
ENUMERATOR = re.compile(r"\b(DS_[A-Z0-9_]+?)\s*=\s*(\d+)\s*,?\s*/\*\*<(.*?)\*/", re.S)
problems, checked = [], 0
for header in sorted(inc.glob("*.h")):
    for m in ENUMERATOR.finditer(header.read_text()):
        name, value, doc = m.group(1), int(m.group(2)), " ".join(m.group(3).split())
        prefix = next((p for p in KINDS if name.startswith(p)), None)
        if prefix is None or name.endswith("_COUNT"):
            continue
        stated = re.search(r"\[([^\]]+)\]", doc)
        if stated is None:
            continue  # a flag or a count described in words
        want = "1" if stated.group(1) == "-" else stated.group(1)
        fn = getattr(lib, KINDS[prefix])
        fn.restype = ctypes.c_char_p
        fn.argtypes = [ctypes.c_int]
        got = fn(value)
        got = got.decode() if got is not None else None
        checked += 1
        if got != want:
            problems.append(f"{header.name}: {name} states [{stated.group(1)}], "
                            f"{KINDS[prefix]}({value}) gives {got!r}")
print(f"signal units: {checked} enumerators with a stated unit checked")
for p in problems:
    print(p)
sys.exit(1 if problems else 0)
