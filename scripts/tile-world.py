#!/usr/bin/env python3
"""Writes a large site of N copies of the building world side by side along x (the "16
buildings side by side" case of issue 15): tile-world.py WORLD.yaml N GAP_M OUT.yaml.

Copy k is the world shifted by k * (width + GAP_M) in x, with its places renamed NAME_k and
its access point ids shifted by k * 1000 (ids must stay <= 65535, so N <= 65). Doors are cut into
the facade walls at both ends of the south corridor (y = SOUTH_CORRIDOR_Y_M), and the route drives
copy 0, leaves by its south-east corner and the east door, crosses the gap into the next copy
through its west door, drives that copy's route, and so on. The LTE cells and every model
parameter are copied unchanged; the name gets an -Nwide suffix. Written for
data/worlds/building.yaml (its route starts and ends at C_SW and has C_SE on the south corridor);
the simulator's route check (every leg clear of every wall) validates the result."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from world_text import split_waypoints  # noqa: E402

SOUTH_CORRIDOR_Y_M = 10.25  # Centre line of the building's south corridor (C_SW, C_SE).
AP_ID_STEP = 1000


def num(v):
    v = round(float(v), 6)
    return str(int(v)) if v == int(v) else repr(v)


def shift_list(body, dx, indices):
    """Shifts the comma-separated numbers at `indices` of a flow list body by dx."""
    parts = [p.strip() for p in body.split(",")]
    for i in indices:
        parts[i] = num(float(parts[i]) + dx)
    return ", ".join(parts)


def shift_pairs(text, dx):
    """Shifts the first number of every innermost [x, y, ...] list in text."""
    return re.sub(r"\[([-0-9.eE+]+)(\s*,[^\[\]]*)\]",
                  lambda m: "[" + num(float(m.group(1)) + dx) + m.group(2) + "]",
                  text)


def shift_items(text, dx):
    text = re.sub(r"\b(segment|rect): \[([^\]]*)\]",
                  lambda m: f"{m.group(1)}: [{shift_list(m.group(2), dx, [0, 2])}]", text)
    text = re.sub(r"\b(pillar|start): \[([^\]]*)\]",
                  lambda m: f"{m.group(1)}: [{shift_list(m.group(2), dx, [0])}]", text)
    return re.sub(r"\b(polyline|polygon): (\[\[.*?\]\])",
                  lambda m: f"{m.group(1)}: {shift_pairs(m.group(2), dx)}", text, flags=re.S)


def blocks(text):
    """Top-level blocks: (key, text) in file order; the leading comment is key None."""
    out, key, cur = [], None, []
    for line in text.splitlines(keepends=True):
        m = re.match(r"^([a-z_]+):", line)
        if m:
            out.append((key, "".join(cur)))
            key, cur = m.group(1), []
        cur.append(line)
    out.append((key, "".join(cur)))
    return out


def sub_block(text, key):
    """The lines of an indented `  key:` entry (up to the next entry at that indent)."""
    m = re.search(rf"^  {key}:.*?(?=^  [a-z_]+:|\Z)", text, re.S | re.M)
    if not m:
        sys.exit(f"tile-world.py: no '{key}' in a block")
    return m


def flow_lines(items, indent="    "):
    lines, line = [], indent
    for w in items:
        if len(line) + len(w) > 96:
            lines.append(line.rstrip())
            line = indent
        line += w + ", "
    lines.append(line.rstrip().rstrip(","))
    return "\n".join(lines)


def tile_walls(text, n, pitch, width):
    items = sub_block(text, "items")
    doors = sub_block(text, "doors")
    head = text[: items.start()]
    item_text = "".join(shift_items(items.group(0).split("\n", 1)[1], k * pitch)
                        for k in range(n))
    door_body = re.search(r"\[(.*)\]", doors.group(0), re.S).group(1)
    door_items = split_waypoints(door_body)
    all_doors = []
    for k in range(n):
        all_doors += [shift_pairs(d, k * pitch) for d in door_items]
        y = num(SOUTH_CORRIDOR_Y_M)
        all_doors += [f"[{num(k * pitch)}, {y}]", f"[{num(k * pitch + width)}, {y}]"]
    return (head + "  items:\n" + item_text + "  doors: [\n" + flow_lines(all_doors) + "]\n" +
            text[doors.end():])


def tile_places(text, n, pitch):
    out = ["places:\n"]
    for k in range(n):
        for m in re.finditer(r"^  ([A-Za-z0-9_]+): \[([^\]]*)\]", text, re.M):
            out.append(f"  {m.group(1)}_{k}: [{shift_list(m.group(2), k * pitch, [0])}]\n")
    return "".join(out)


def tile_route(text, n, pitch):
    m = re.search(r"^  waypoints: \[(.*?)\]\n", text, re.S | re.M)
    if not m:
        sys.exit("tile-world.py: no 'route: waypoints: [...]' block")
    items = split_waypoints(m.group(1))
    if items[0] != "C_SW" or items[-1] != "C_SW":
        sys.exit("tile-world.py: the route must start and end at C_SW")
    route = []
    for k in range(n):
        copy = [f"{w}_{k}" if not w.startswith("[") else shift_pairs(w, k * pitch) for w in items]
        route += copy if k == 0 else copy[1:]
        if k + 1 < n:  # South-east corner, out by the east door, in by the next west door.
            route += [f"C_SE_{k}", f"C_SW_{k + 1}"]
    return text[: m.start()] + "  waypoints: [\n" + flow_lines(route) + "]\n" + text[m.end():]


def tile_aps(text, n, pitch):
    m = re.search(r"^  aps:\n((?:    - .*\n)+)", text, re.M)
    if not m:
        sys.exit("tile-world.py: no 'wifi: aps:' list")
    lines = m.group(1).splitlines(keepends=True)
    out = []
    for k in range(n):
        for line in lines:
            line = re.sub(r"\bid: (\d+)", lambda i: f"id: {int(i.group(1)) + k * AP_ID_STEP}", line)
            out.append(re.sub(r"\bposition: \[([^\]]*)\]",
                              lambda p: f"position: [{shift_list(p.group(1), k * pitch, [0])}]",
                              line))
    return text[: m.start()] + "  aps:\n" + "".join(out) + text[m.end():]


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: tile-world.py WORLD.yaml N GAP_M OUT.yaml")
    src, n, gap, dst = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
    if not 1 <= n <= 65 or gap < 0.5:
        sys.exit(f"{src}: N must be in [1, 65] and GAP_M >= 0.5")
    text = open(src).read()
    xs = [float(v) for v in re.findall(r"\brect: \[([-0-9.]+), [-0-9.]+, ([-0-9.]+)",
                                       text) for v in v]
    width = max(xs) - min(xs)
    pitch = width + gap
    out = []
    for key, body in blocks(text):
        if key == "name":
            body = re.sub(r"^name: (\S+)", lambda k: f"name: {k.group(1)}-{n}wide", body)
        elif key == "walls":
            body = tile_walls(body, n, pitch, width)
        elif key == "places":
            body = tile_places(body, n, pitch)
        elif key == "route":
            body = tile_route(body, n, pitch)
        elif key == "wifi":
            body = tile_aps(body, n, pitch)
        out.append(body)
    open(dst, "w").write("".join(out))


if __name__ == "__main__":
    main()
