#!/usr/bin/env python3
"""The include graph of the sources, between the top-level folders and between the engine's
subfolders (libdem/<folder>) and between the tools' (tools/<folder>), checked against the layer order below: the one place that order
is written (ARCHITECTURE.md, "Layers", draws it; a ctest test, layers.include_graph, runs this).

Usage: check_layers.py [SOURCE_DIR]   (default: the folder above tools/)

Prints both graphs (an edge `a -> b  n` means n #include lines of a's files name b's headers),
then every violation, and exits 1 if there is one:
  * an include that climbs: a folder including one of its own layer or of a layer above it
    (this alone rules out cycles; the cycles found are printed as well),
  * a folder in no layer (a new folder: add it to its layer below),
  * a quoted include whose folder does not say where it lives: one without a folder
    ("x.hpp"; a header generated into the build tree excepted), or one that names no file of
    ours relative to the including file or to an include root (thermodem/<folder>/, tools/,
    fmi_wrapper/).
Standard library only: no build needed.
"""
import collections
import os
import re
import sys

# Each layer may include only the layers before it. Top level: the engine and the scenario
# reader, the file encodings, the scenario setup, the FMUs and the FMU importer, the driver
# and the Python module.
TOP_LAYERS = [["libdem"], ["checkpoints"], ["setup"], ["fmi_wrapper"], ["tools"]]
# Inside libdem/ (the engine target dem, and dem_scenario).
ENGINE_LAYERS = [
    ["core"],
    ["analysis", "bonds"],
    ["builder", "failure", "integrator"],
    ["engine"],
    ["probes", "thermal"],
    ["stepper"],
    ["virtual_tests"],
    ["static"],
    ["scenario"],
]
# Inside tools/: the driver (the library that runs scenarios, sweeps and calibrations into run
# folders), then its front ends, the commands and the Python module (neither includes the
# other), and the micro-benchmarks, which include nothing of ours.
TOOLS_LAYERS = [["driver", "microbench"], ["cli", "python"]]
# The folders whose sources are read (tests/ and examples/ may include any layer).
SCANNED = ["libdem", "checkpoints", "setup", "fmi_wrapper", "tools"]
# Where "thermodem/<folder>/x.hpp" lives (the build tree's include/thermodem/ links, CMakeLists.txt).
THERMODEM_FOLDERS = {"checkpoints": "checkpoints", "setup": "setup"}  # others: libdem/<folder>
# Include roots besides the including file's folder (target_include_directories of the front ends).
INCLUDE_ROOTS = ["tools", "fmi_wrapper"]
# Headers generated into the build tree (not in the sources).
GENERATED = {"default_scenario.hpp"}
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def resolve(source_dir, including, name):
    """The file (relative to source_dir) a quoted include names, or None."""
    candidates = [os.path.join(os.path.dirname(including), name)]
    parts = name.split("/")
    if parts[0] == "thermodem" and len(parts) > 2:
        base = THERMODEM_FOLDERS.get(parts[1], "libdem/" + parts[1])
        candidates.append(os.path.join(base, *parts[2:]))
    candidates += [os.path.join(root, name) for root in INCLUDE_ROOTS]
    for c in candidates:
        if os.path.isfile(os.path.join(source_dir, c)):
            return os.path.normpath(c)
    return None


def includes(source_dir):
    """(including file, included file or None, include text) for every quoted include."""
    for top in SCANNED:
        for folder, _, files in os.walk(os.path.join(source_dir, top)):
            for f in sorted(files):
                if not f.endswith(SOURCE_SUFFIXES):
                    continue
                rel = os.path.relpath(os.path.join(folder, f), source_dir)
                with open(os.path.join(source_dir, rel), errors="replace") as text:
                    for m in INCLUDE.finditer(text.read()):
                        yield rel, resolve(source_dir, rel, m.group(1)), m.group(1)


def rank_of(layers):
    return {folder: k for k, layer in enumerate(layers) for folder in layer}


def cycles(edges):
    """The strongly connected components of more than one folder (Tarjan)."""
    graph = collections.defaultdict(set)
    for a, b in edges:
        graph[a].add(b)
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def check(title, edges, layers, folders, prefix=""):
    """Prints one graph; returns its violations (folders named as prefix + folder)."""
    rank = rank_of(layers)
    print(f"{title} (layers, lowest first: {' < '.join('/'.join(layer) for layer in layers)})")
    for (a, b), n in sorted(edges.items()):
        print(f"  {a} -> {b}  {n}")
    problems = [f"{prefix}{f} is in no layer: add it to its layer in tools/check_layers.py"
                for f in sorted(folders) if f not in rank]
    for (a, b), n in sorted(edges.items()):
        if a in rank and b in rank and rank[b] >= rank[a]:
            problems.append(f"{a} includes {b} ({n} includes), which is not below it")
    for comp in cycles(edges):
        problems.append("cycle between " + ", ".join(comp))
    return problems


def main(argv):
    source_dir = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    top, engine, tools = collections.Counter(), collections.Counter(), collections.Counter()
    top_folders, engine_folders, tools_folders = set(), set(), set()
    problems = []
    for frm, to, name in includes(source_dir):
        a = frm.split("/")
        if a[0] == "libdem" and len(a) > 2:
            engine_folders.add(a[1])
        if a[0] == "tools" and len(a) > 2:
            tools_folders.add(a[1])
        top_folders.add(a[0])
        if "/" not in name and name not in GENERATED:
            problems.append(f'{frm}: #include "{name}" does not name its folder (write "<folder>/{name}")')
            continue
        if to is None:
            if name not in GENERATED:
                problems.append(f'{frm}: #include "{name}" names no file of ours (relative to its folder, '
                                f"thermodem/<folder>/ or {', '.join(r + '/' for r in INCLUDE_ROOTS)})")
            continue
        b = to.split("/")
        if a[0] != b[0]:
            top[(a[0], b[0])] += 1
        elif a[0] == "libdem" and len(a) > 2 and len(b) > 2 and a[1] != b[1]:
            engine[(a[1], b[1])] += 1
        elif a[0] == "tools" and len(a) > 2 and len(b) > 2 and a[1] != b[1]:
            tools[(a[1], b[1])] += 1
    problems += check("Top-level folders", top, TOP_LAYERS, top_folders)
    problems += check("Engine folders (libdem/)", engine, ENGINE_LAYERS, engine_folders, "libdem/")
    problems += check("Tools folders (tools/)", tools, TOOLS_LAYERS, tools_folders, "tools/")
    if problems:
        print("\nViolations:")
        for p in problems:
            print("  " + p)
        return 1
    print("\nNo include climbs, no cycle.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
