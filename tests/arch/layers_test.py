#!/usr/bin/env python3
"""Checks the library layers of docs/architecture.md against the build (ctest architecture.layers).

Inputs: link_graph.txt (written by tests/arch/CMakeLists.txt at configure time: every rs_*
library and rs-* stage with its sources and direct link libraries), the layer table of
docs/architecture.md, and the sources' #include "pipeline/..." lines. Fails (exit 1, one line
per problem) when
  * a library of the build is missing from the table, or the table names one the build lacks;
  * a library links one of its own or a higher layer, or one marked "top layer and stages
    only" from below the top layer;
  * a file includes a header of a library that its own library does not link (transitively).
"""
import argparse
import os
import re
import sys

STAGE_LAYER = 100  # Stage executables: above every library.


def read_doc(path):
    """{library: (layer, top_only)} from the rows '| <n> | `rs_x` | ... | <linked by> |'."""
    layers = {}
    row = re.compile(r"^\|\s*(\d+)\s*\|\s*`(rs_[a-z0-9_]+)`\s*\|(.*)\|\s*$")
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = row.match(line.strip())
            if not m:
                continue
            name = m.group(2)
            if name in layers:
                raise SystemExit(f"{path}: {name} is listed twice")
            linked_by = m.group(3).split("|")[-1].strip()
            layers[name] = (int(m.group(1)), linked_by == "top layer and stages only")
    if not layers:
        raise SystemExit(f"{path}: no layer table rows found")
    return layers


def read_graph(path):
    """{target: (type, [sources], [links])}."""
    graph = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            name, kind, sources, links = line.rstrip("\n").split("|")
            graph[name] = (kind, sources.split(), links.split())
    return graph


def closure(graph, target):
    """Every rs_ target that `target` links, directly or through another."""
    seen, todo = set(), [target]
    while todo:
        for dep in graph.get(todo.pop(), ("", [], []))[2]:
            if dep in graph and dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def owners(graph):
    """{repo-relative file: owning target}; a header belongs to the target of its .cc, or else
    to the library of its directory (pipeline/<dir>/ -> rs_<dir>)."""
    own = {}
    for name, (_, sources, _) in graph.items():
        for s in sources:
            own[s] = name
            if s.endswith(".cc"):
                own.setdefault(s[:-3] + ".h", name)
    return own


def owner_of(own, path):
    if path in own:
        return own[path]
    parts = path.split("/")
    if len(parts) == 3 and parts[0] == "pipeline":
        return "rs_" + parts[1]
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--graph", required=True)
    ap.add_argument("--doc", required=True)
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    doc = read_doc(args.doc)
    graph = read_graph(args.graph)
    problems = []

    libs = {n for n, (kind, _, _) in graph.items() if kind == "STATIC_LIBRARY"}
    for n in sorted(libs - doc.keys()):
        problems.append(f"{n}: a library of the build that {args.doc} does not list")
    for n in sorted(doc.keys() - libs):
        problems.append(f"{n}: listed in {args.doc} but not a library of the build")

    def layer(n):
        return STAGE_LAYER if graph[n][0] == "EXECUTABLE" else doc.get(n, (None,))[0]

    top_layer = max(l for l, _ in doc.values())
    edges = 0
    for n in sorted(graph):
        for dep in graph[n][2]:
            if dep not in graph or layer(n) is None or dep not in doc:
                continue
            edges += 1
            dep_layer, top_only = doc[dep]
            if dep_layer >= layer(n):
                problems.append(f"{n} (layer {layer(n)}) links {dep} (layer {dep_layer}): "
                                f"a library links only lower layers")
            elif top_only and layer(n) < top_layer:
                problems.append(f"{n} (layer {layer(n)}) links {dep}, which only the top "
                                f"layer ({top_layer}) and the stages may link")

    own = owners(graph)
    include = re.compile(r'^\s*#\s*include\s+"(pipeline/[^"]+)"')
    files = 0
    for top in ("pipeline", "stages"):
        for dirpath, _, names in os.walk(os.path.join(args.root, top)):
            for fname in sorted(names):
                if not fname.endswith((".h", ".cc", ".cpp")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, fname), args.root)
                me = owner_of(own, rel)
                if me not in graph:
                    continue  # Not built (e.g. rosbag1.cc without ROS 1).
                files += 1
                allowed = closure(graph, me) | {me}
                with open(os.path.join(args.root, rel), encoding="utf-8") as f:
                    for lineno, line in enumerate(f, 1):
                        m = include.match(line)
                        if not m:
                            continue
                        dep = owner_of(own, m.group(1))
                        if dep is not None and dep not in allowed:
                            problems.append(f"{rel}:{lineno}: includes {m.group(1)} of {dep}, "
                                            f"which {me} does not link")

    for p in problems:
        print("architecture.layers: " + p)
    print(f"architecture.layers: {len(libs)} libraries, {edges} rs_ link edges, {files} files' "
          f"includes checked against {args.doc}: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
