#!/usr/bin/env python3
"""The module picture in docs/architecture.md against the libraries CMake links.

usage: module_graph_check.py ARCHITECTURE_MD MODULE_GRAPH_TXT
MODULE_GRAPH_TXT is written by the top-level CMakeLists.txt: one line per module, `name: <LINK_LIBRARIES>`.
Fails on a sonopath edge that one side has and the other lacks, or a module only one side knows.
"""
import re
import sys


def doc_edges(path):
    text = open(path, encoding="utf-8").read()
    m = re.search(r"<!-- module-graph: begin -->(.*?)<!-- module-graph: end -->", text, re.S)
    if not m:
        sys.exit(f"{path}: no module-graph table")
    edges = {}
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 2 or cells[0] in ("module", "") or set(cells[0]) <= set("-"):
            continue
        edges[cells[0]] = set(cells[1].split())
    return edges


def cmake_edges(path):
    edges = {}
    for line in open(path, encoding="utf-8"):
        name, _, libs = line.partition(":")
        if not name.strip():
            continue
        deps = set()
        for lib in libs.replace(";", " ").split():
            # LINK_LIBRARIES spells them sonopath::x (and $<LINK_ONLY:…> for private ones of static libraries)
            hit = re.fullmatch(r"(?:\$<LINK_ONLY:)?sonopath::(\w+)>?", lib)
            if hit:
                deps.add(hit.group(1))
        edges[name.strip()] = deps
    return edges


def main():
    doc, built = doc_edges(sys.argv[1]), cmake_edges(sys.argv[2])
    # Edges between modules only (a module's own helper libraries, e.g. dds_messages, are not modules).
    built = {m: deps & set(built) for m, deps in built.items()}
    faults = []
    for module in sorted(set(doc) | set(built)):
        if module not in built:
            faults.append(f"{module}: in the picture, not a module CMake builds")
            continue
        if module not in doc:
            faults.append(f"{module}: built, missing from the picture")
            continue
        for dep in sorted(built[module] - doc[module]):
            faults.append(f"{module} -> {dep}: CMake links it, the picture lacks it")
        for dep in sorted(doc[module] - built[module]):
            faults.append(f"{module} -> {dep}: in the picture, CMake does not link it")
    for f in faults:
        print(f)
    print(f"module graph: {len(built)} modules, {sum(map(len, built.values()))} edges, {len(faults)} faults")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main())
