#!/usr/bin/env python3
"""Writes a variant of a case file: the base case with some values changed.

    tools/case_variant.py BASE.toml OUT.toml key=value [key=value ...]

Keys are dotted as for `icedem run --set` (plate.packing, structure.position, bond.sigma_b_max,
run.end_time); values are TOML (numbers, "strings", [arrays], true/false). A key that the base
lacks is added to its table. The variant keeps the base's title with the changes appended, so
that a batch of variants names each one; comments are not kept. Needs Python 3.11 (tomllib).
"""
import math
import sys
import tomllib


def toml_value(v):
    """A Python value as TOML (also NaN, infinities and inline tables, for tools/fuzz.py)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and (math.isnan(v) or math.isinf(v)):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise ValueError(f"case_variant.py: cannot write {v!r}")


def dump(doc):
    lines = []
    for key, value in doc.items():
        if not isinstance(value, (dict, list)) or (isinstance(value, list) and not all(isinstance(x, dict) for x in value)):
            lines.append(f"{key} = {toml_value(value)}")
    for key, value in doc.items():
        if isinstance(value, dict):
            lines.append(f"\n[{key}]")
            lines += [f"{k} = {toml_value(v)}" for k, v in value.items()]
        elif isinstance(value, list) and value and all(isinstance(x, dict) for x in value):
            for item in value:
                lines.append(f"\n[[{key}]]")
                lines += [f"{k} = {toml_value(v)}" for k, v in item.items()]
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    base, out, changes = argv[0], argv[1], argv[2:]
    with open(base, "rb") as f:
        doc = tomllib.load(f)
    notes = []
    for change in changes:
        key, sep, text = change.partition("=")
        if not sep:
            sys.exit(f"case_variant.py: '{change}' is not key=value")
        value = tomllib.loads("v = " + text)["v"]
        *tables, name = key.split(".")
        node = doc
        for t in tables:
            node = node.setdefault(t, {})
        node[name] = value
        notes.append(f"{key}={text}")
    doc["title"] = doc.get("title", "case") + " [" + ", ".join(notes) + "]"
    with open(out, "w") as f:
        f.write(dump(doc))


if __name__ == "__main__":
    main(sys.argv[1:])
