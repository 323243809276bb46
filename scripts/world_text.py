"""Helpers shared by the scripts that rewrite world YAML text (repeat-route.py, tile-world.py)."""


def split_waypoints(body):
    """Items of a flow list of waypoints (names or [x, y]), split on commas outside brackets;
    '#' comments dropped."""
    body = "\n".join(line.split("#")[0] for line in body.split("\n"))
    items, depth, cur = [], 0, ""
    for ch in body:
        if ch == "," and depth == 0:
            items.append(cur.strip())
            cur = ""
            continue
        depth += ch == "["
        depth -= ch == "]"
        cur += ch
    if cur.strip():
        items.append(cur.strip())
    return items
