#!/usr/bin/env python3
"""Checks that bfsim's library folders include each other only downwards.

The order is stated once, as BFSIM_LAYERS in the top-level CMakeLists.txt (bottom first). Taking
src/<F>/ and include/bfsim/<F>/ as one folder F, a file in F may include headers of F and of the
folders below it, never of one above: the folder graph then has no cycles. A folder of src/ or
include/bfsim/ that the order does not name is an error too, so a new folder has to take its place.

  check_layers.py [--root DIR]   exit 0 when every include points down; else one line per
                                 include pointing up (file:line: ...), exit 1
  check_layers.py --self-test    builds a small tree with one upward include and checks that it
                                 is the one reported (so the check itself can fail)
"""
import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')


def layers_of(root):
    text = open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8").read()
    m = re.search(r"set\(BFSIM_LAYERS\s+([^)]*)\)", text)
    if not m:
        raise SystemExit("check_layers: CMakeLists.txt: no set(BFSIM_LAYERS ...)")
    return m.group(1).split()


def folder_of(root, path):
    """The library folder a file under src/ or include/bfsim/ belongs to, or None."""
    rel = os.path.relpath(path, root).split(os.sep)
    if len(rel) >= 3 and rel[0] == "src":
        return rel[1]
    if len(rel) >= 4 and rel[0] == "include" and rel[1] == "bfsim":
        return rel[2]
    return None


def target_of(root, path, quote, name):
    """The folder an #include names: bfsim/F/..., a path relative to the file, or src/F/..."""
    parts = name.split("/")
    if parts[0] == "bfsim":
        return parts[1] if len(parts) >= 3 else "(top)"  # bfsim/version.hpp: generated, no deps
    if quote != '"':
        return None  # a system header
    for base in (os.path.dirname(path), os.path.join(root, "src")):
        cand = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(cand):
            return folder_of(root, cand)
    # A quoted path with a folder that names no file of ours: a folder that was renamed or
    # removed (it would compile only through a stale include path). Reported, never skipped.
    return "(missing)" if "/" in name else None


def check(root):
    order = layers_of(root)
    rank = {f: i for i, f in enumerate(order)}
    problems = []
    for top in (os.path.join(root, "src"), os.path.join(root, "include", "bfsim")):
        for name in sorted(os.listdir(top)):
            if os.path.isdir(os.path.join(top, name)) and name not in rank:
                problems.append(f"{os.path.relpath(os.path.join(top, name), root)}: folder not in "
                                f"BFSIM_LAYERS ({' '.join(order)})")
        for dirpath, _, files in os.walk(top):
            for fn in sorted(files):
                path = os.path.join(dirpath, fn)
                here = folder_of(root, path)
                if here is None or here not in rank:
                    continue
                with open(path, encoding="utf-8", errors="replace") as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        there = target_of(root, path, m.group(1), m.group(2))
                        if there in (None, "(top)", here):
                            continue
                        if there == "(missing)":
                            problems.append(f"{os.path.relpath(path, root)}:{lineno}: includes "
                                            f"{m.group(2)}: no such file in the project")
                            continue
                        if there not in rank:
                            problems.append(f"{os.path.relpath(path, root)}:{lineno}: includes "
                                            f"{m.group(2)}: folder '{there}' is not in BFSIM_LAYERS")
                        elif rank[there] > rank[here]:
                            problems.append(f"{os.path.relpath(path, root)}:{lineno}: includes "
                                            f"{m.group(2)}: '{there}' is above '{here}' "
                                            f"(order: {' < '.join(order)})")
    return order, problems


def self_test():
    with tempfile.TemporaryDirectory() as d:
        def put(rel, text):
            p = os.path.join(d, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            open(p, "w").write(text)
        put("CMakeLists.txt", "set(BFSIM_LAYERS core model sim)\n")
        put("include/bfsim/core/vec.hpp", "#include <vector>\n")
        put("include/bfsim/model/model.hpp", '#include "bfsim/core/vec.hpp"\n')
        put("src/model/model.cpp", '#include "bfsim/model/model.hpp"\n#include "local.hpp"\n'
            '#include "sim/engine.hpp"\n')  # the last one points up, through src/
        put("src/model/local.hpp", "\n")
        put("src/sim/engine.hpp", '#include "../model/local.hpp"\n')
        put("src/sim/step.cpp", '#include "bfsim/model/model.hpp"\n#include "bfsim/version.hpp"\n')
        expected = ["src/model/model.cpp:3: includes sim/engine.hpp: 'sim' is above 'model' "
                    "(order: core < model < sim)"]
        _, problems = check(d)
        if problems != expected:
            print("check_layers --self-test: expected", expected, "got", problems)
            return 1
        put("src/sim/old.cpp", '#include "spec/text.hpp"\n')  # a folder that no longer exists
        expected.append("src/sim/old.cpp:1: includes spec/text.hpp: no such file in the project")
        _, problems = check(d)
        if problems != expected:
            print("check_layers --self-test: expected", expected, "got", problems)
            return 1
        put("src/extra/x.cpp", "\n")
        _, problems = check(d)
        if not any(p.startswith("src/extra: folder not in BFSIM_LAYERS") for p in problems):
            print("check_layers --self-test: an unlisted folder was not reported:", problems)
            return 1
    print("check_layers --self-test: 3 passed, 0 failed")
    return 0


def main(argv):
    if "--self-test" in argv:
        return self_test()
    root = argv[argv.index("--root") + 1] if "--root" in argv else \
        os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    order, problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"check_layers: {len(problems)} include(s) against the order {' < '.join(order)}")
        return 1
    print(f"check_layers: every include points down ({' < '.join(order)})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
