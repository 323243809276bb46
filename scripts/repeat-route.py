#!/usr/bin/env python3
"""Writes a copy of a world whose route is driven N times (revisited space, as when the same site
is mapped every day): repeat-route.py WORLD.yaml N OUT.yaml. The route must end where it starts;
the repeats are joined without a zero-length leg. Everything else (walls, transmitters, seeds) is
copied unchanged; the name gets an -Nx suffix."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_text import split_waypoints  # noqa: E402


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: repeat-route.py WORLD.yaml N OUT.yaml")
    src, n, dst = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    if n < 1:
        sys.exit(f"{src}: N must be >= 1")
    text = open(src).read()
    m = re.search(r"^  waypoints: \[(.*?)\]\n", text, re.S | re.M)
    if not m:
        sys.exit(f"{src}: no 'route: waypoints: [...]' block")
    items = split_waypoints(m.group(1))
    if items[0] != items[-1]:
        sys.exit(f"{src}: the route must end at its first waypoint ({items[0]} vs {items[-1]})")
    route = items + (items[1:] * (n - 1))
    lines, line = [], "    "
    for w in route:
        if len(line) + len(w) > 96:
            lines.append(line.rstrip())
            line = "    "
        line += w + ", "
    lines.append(line.rstrip().rstrip(","))
    new = "  waypoints: [\n" + "\n".join(lines) + "]\n"
    text = text[: m.start()] + new + text[m.end():]
    text = re.sub(r"^name: (\S+)", lambda k: f"name: {k.group(1)}-{n}x", text, count=1, flags=re.M)
    open(dst, "w").write(text)


if __name__ == "__main__":
    main()
