#!/usr/bin/env python3
"""The layer rule inside each crate, checked: no file imports a file that imports it back
(cycles among files, a folder's mod.rs and its own children aside), and no module imports one
above it in the crate's layer order. Between crates the compiler keeps the order (each layer is
a crate); inside a crate this does.

Usage: tools/layers.py [CRATE_SRC ...]   (default: every crate of the workspace)
Prints each finding and a summary line per crate; exits 1 on any finding.
"""
import os
import re
import sys

# Inside a crate, lower groups may not import higher ones (by top-level module). Modules not
# named here are free. The core's order is rotation < dynamics < scene < figure (the text and
# math helpers below the scene, the image types and the summaries of convert/simulate above).
LAYERS = {
    "crates/rotviz-core/src": "rotation timings text | dynamics math | scene | figure | image convert simulate",
    "crates/rotviz-pipeline/src": "knob | plan | request | drawer | draw error | picture animation sequence | sink shard",
    "src": "cli | main",
}


def module_of(path):
    parts = path[:-3].split("/")
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return parts


def strip_tests(text):
    # Unit tests come last in a file (the house's habit).
    m = re.search(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text)
    return text[: m.start()] if m else text


def check(src, order):
    files = {}
    for root, _, names in os.walk(src):
        for n in names:
            if n.endswith(".rs"):
                p = os.path.relpath(os.path.join(root, n), src)
                with open(os.path.join(root, n), encoding="utf-8") as f:
                    files[p] = f.read()
    mods = {tuple(module_of(p)): p for p in files}

    def resolve(segs):
        for k in range(len(segs), 0, -1):
            if tuple(segs[:k]) in mods:
                return mods[tuple(segs[:k])]
        return None

    edges = {}
    for p, text in files.items():
        body = re.sub(r"//[^\n]*", "", strip_tests(text))
        here = module_of(p)
        targets = set()
        for m in re.finditer(r"\bcrate((?:::\w+)+)", body):
            t = resolve(m.group(1).split("::")[1:])
            if t and t != p:
                targets.add(t)
        for m in re.finditer(r"\b((?:super::)+)((?:\w+::)*\w+)", body):
            base = here[: len(here) - m.group(1).count("super::")]
            t = resolve(base + m.group(2).split("::"))
            if t and t != p:
                targets.add(t)
        edges[p] = targets

    # Strongly connected components (Tarjan), iteratively.
    index, low, on, stack, sccs, counter = {}, {}, set(), [], [], [0]
    for start in files:
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges[w]))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    sccs.append(sorted(comp))

    def top(p):
        m = module_of(p)
        return m[0] if m else "lib"

    def parent_and_children(comp):
        # A folder's mod.rs and the files inside that folder (it re-exports them, they use its
        # items) is how Rust modules are written; a file outside the folder is a real cycle.
        for m in comp:
            if m.endswith("mod.rs"):
                folder = os.path.dirname(m)
                if all(p == m or p.startswith(folder + os.sep) for p in comp):
                    return True
        return False

    findings = [f"cycle: {' <-> '.join(c)}" for c in sccs if not parent_and_children(c)]
    rank = {}
    for i, group in enumerate(order.split("|")):
        for name in group.split():
            rank[name] = i
    for p, targets in sorted(edges.items()):
        for t in sorted(targets):
            a, b = top(p), top(t)
            if a in rank and b in rank and rank[b] > rank[a]:
                findings.append(f"upward: {p} ({a}) imports {t} ({b})")
    return findings, len(files)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    srcs = sys.argv[1:] or sorted(
        [os.path.join("crates", c, "src") for c in os.listdir(os.path.join(root, "crates"))]
        + ["src", "python/src"]
    )
    failed = False
    for src in srcs:
        findings, count = check(os.path.join(root, src), LAYERS.get(src, ""))
        for f in findings:
            print(f"{src}: {f}")
        print(f"{src}: {count} files, {len(findings)} findings")
        failed |= bool(findings)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
