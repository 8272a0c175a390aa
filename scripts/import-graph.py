#!/usr/bin/env python3
"""The crate's module import graph: which src/ file imports which (crate::, super::), its
cycles, and the largest files. Usage: scripts/import-graph.py [--dot]"""
import os, re, sys, itertools

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")

def module_of(path):
    rel = os.path.relpath(path, ROOT)[:-3]
    parts = rel.split(os.sep)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return "::".join(parts) or "crate"

files = {}
for d, _, fs in os.walk(ROOT):
    for f in fs:
        if f.endswith(".rs"):
            p = os.path.join(d, f)
            files[module_of(p)] = p
mods = set(files)

def resolve(base, path):
    """Longest known module prefix of a crate:: path."""
    parts = path.split("::")
    for n in range(len(parts), 0, -1):
        m = "::".join(parts[:n])
        if m in mods:
            return m
    return None

edges = {m: set() for m in mods}
use_re = re.compile(r"(?:crate|super)(?:::[A-Za-z_][A-Za-z0-9_]*|::\{)+")
for m, p in files.items():
    text = open(p).read()
    text = re.sub(r"#\[cfg\(test\)\]\s*mod tests\s*\{.*", "", text, flags=re.S)
    text = re.sub(r"//[^\n]*", "", text)
    for hit in re.finditer(r"\b(crate|super)((?:::[A-Za-z_][A-Za-z0-9_]*)+)", text):
        kind, rest = hit.group(1), hit.group(2)[2:]
        if kind == "crate":
            target = resolve(m, rest)
        else:
            is_mod_file = os.path.basename(p) == "mod.rs"
            parent = m if is_mod_file else "::".join(m.split("::")[:-1])
            parent = "::".join(parent.split("::")[:-1]) if is_mod_file else parent
            target = resolve(m, (parent + "::" + rest) if parent else rest)
        if target and target != m and not m.startswith(target + "::") and not target.startswith(m + "::"):
            edges[m].add(target)

def top(m):
    return m.split("::")[0]

# Cycles between files (strongly connected components, Tarjan).
index, low, stack, on, sccs, counter = {}, {}, [], set(), [], itertools.count()
def strong(v):
    index[v] = low[v] = next(counter); stack.append(v); on.add(v)
    for w in edges[v]:
        if w not in index:
            strong(w); low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop(); on.discard(w); comp.append(w)
            if w == v: break
        if len(comp) > 1: sccs.append(sorted(comp))
sys.setrecursionlimit(10000)
for v in sorted(mods):
    if v not in index: strong(v)

if "--dot" in sys.argv:
    print("digraph imports {")
    for a in sorted(edges):
        for b in sorted(edges[a]):
            print(f'  "{a}" -> "{b}";')
    print("}")
    sys.exit(0)

print(f"{len(mods)} modules, {sum(len(e) for e in edges.values())} imports between them")
print(f"file-level cycles: {len(sccs)}")
for c in sccs:
    print("  " + " <-> ".join(c))
tops = {top(m) for m in mods}
tedges = {(top(a), top(b)) for a in edges for b in edges[a] if top(a) != top(b)}
cyc = sorted({tuple(sorted((a, b))) for (a, b) in tedges if (b, a) in tedges})
print(f"top-level module pairs importing each other: {len(cyc)}")
for a, b in cyc:
    print(f"  {a} <-> {b}")
sizes = sorted(((sum(1 for _ in open(p)), os.path.relpath(p, os.path.join(ROOT, ".."))) for p in files.values()), reverse=True)
print("largest files:")
for n, p in sizes[:8]:
    print(f"  {n:5d} {p}")
