"""Rewrite ``tests/data/api_snapshot.json``, the numbers ``test_public_api.py`` freezes.

Run by hand, from anywhere, after a change that is meant to move them (and say why in the
commit)::

    python tests/make_api_snapshot.py

It prints the time each entry took (the fast ones are the suite's; keep each well under
0.25 s). Not a test module: pytest does not collect it, and importing it does nothing.
"""

from __future__ import annotations

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SNAPSHOT = os.path.join(HERE, "data", "api_snapshot.json")


def _dump(sections):
    """JSON with one key per line (so a diff shows which numbers moved)."""
    lines = ["{"]
    for i, (section, values) in enumerate(sections.items()):
        lines.append(f"  {json.dumps(section)}: {{")
        items = sorted(values.items())
        for j, (key, value) in enumerate(items):
            comma = "," if j < len(items) - 1 else ""
            lines.append(f"    {json.dumps(key)}: {json.dumps(value, allow_nan=False)}{comma}")
        lines.append("  }" + ("," if i < len(sections) - 1 else ""))
    lines.append("}")
    return "\n".join(lines) + "\n"


def main():
    sys.path.insert(0, HERE)
    import api_calls

    sections = {}
    for section, slow in (("fast", False), ("slow", True)):
        timings = {}
        values = api_calls.snapshot(slow=slow, timings=timings)
        sections[section] = {key: api_calls.to_json(v) for key, v in values.items()}
        print(
            f"{section}: {len(values)} numbers from {len(timings)} entries, "
            f"{sum(timings.values()):.2f} s; slowest:"
        )
        for what, seconds in sorted(timings.items(), key=lambda kv: -kv[1])[:5]:
            print(f"  {seconds:.3f} s  {what}")
    os.makedirs(os.path.dirname(SNAPSHOT), exist_ok=True)
    with open(SNAPSHOT, "w") as f:
        f.write(_dump(sections))
    print(f"wrote {SNAPSHOT}")


if __name__ == "__main__":
    main()
