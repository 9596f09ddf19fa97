#!/usr/bin/env python3
"""Import cycles between the library's modules.

Reads the files of the library's modules (those src/lib.rs declares), or
with CRATE=bin those of the binary (src/main.rs and its `mod`s), drops comments and string literals, collects the `crate::a::b`
paths each file uses (in `use` lines and in code), and builds the graph
"module -> module it uses" at the chosen depth (1: top-level modules such as
`db`, `pipeline`; 2: `db::io`, `pipeline::leaks`, ...). A use of a module's
own descendants or ancestors is not an edge (a parent re-exporting its child
is not a cycle between stages). Prints every strongly connected component
of more than one module, with one edge path round it; exits 1 when there is one.

    python3 scripts/module-cycles.py [--depth 1|2] [SRC]
"""
import os
import re
import sys

depth = 1
args = sys.argv[1:]
if args[:1] == ["--depth"]:
    depth = int(args[1])
    args = args[2:]
src = args[0] if args else os.path.join(os.path.dirname(__file__), "..", "src")
src = os.path.normpath(src)

def module_of(path):
    rel = os.path.relpath(path, src)[:-3].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return rel


def strip(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r'r#*"(?:.|\n)*?"#*', '""', text)
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    text = re.sub(r"//[^\n]*", "", text)
    return text


def declared(root):
    """Top-level modules a crate root declares (`mod x;` / `pub mod x;`)."""
    return re.findall(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+([a-z_][a-z0-9_]*)\s*;", strip(open(root, encoding="utf-8").read()), re.M)


def crate_files(root):
    out = [root]
    for m in declared(root):
        if os.path.exists(os.path.join(src, m + ".rs")):
            out.append(os.path.join(src, m + ".rs"))
        for r, _, names in os.walk(os.path.join(src, m)):
            out += [os.path.join(r, n) for n in names if n.endswith(".rs")]
    return out


crate = os.environ.get("CRATE", "lib")
files = crate_files(os.path.join(src, "main.rs" if crate == "bin" else "lib.rs"))
edges = {}
for f in files:
    me = module_of(f)
    if not me:
        continue
    text = strip(open(f, encoding="utf-8").read())
    # `use crate::{a::b, c}` groups: expand one level.
    paths = []
    for m in re.finditer(r"crate::\{([^}]*)\}", text):
        paths += [p.strip() for p in m.group(1).split(",")]
    paths += re.findall(r"crate::((?:[a-z_][a-z0-9_]*::)*[a-z_][a-z0-9_]*)", text)
    for p in paths:
        parts = [x for x in p.split("::") if x and re.match(r"^[a-z_][a-z0-9_]*$", x)]
        if not parts or parts[0] in ("self", "super"):
            continue
        # The longest prefix (at most `depth` long) that is a module, not an item.
        b = ()
        for n in range(1, min(depth, len(parts)) + 1):
            q = parts[:n]
            if os.path.exists(os.path.join(src, *q) + ".rs") or os.path.isdir(os.path.join(src, *q)):
                b = tuple(q)
            else:
                break
        a = tuple(me[:depth])
        if not b or a == b or a[: len(b)] == b or b[: len(a)] == a:
            continue
        edges.setdefault(a, {}).setdefault(b, f)

# Tarjan's strongly connected components.
index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]


def visit(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on.add(v)
    for w in edges.get(v, {}):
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
        comps.append(comp)


sys.setrecursionlimit(10000)
nodes = set(edges) | {b for e in edges.values() for b in e}
for v in sorted(nodes):
    if v not in index:
        visit(v)

name = lambda m: "::".join(m)
cycles = [sorted(c) for c in comps if len(c) > 1]
for c in cycles:
    print("cycle:", " ".join(name(m) for m in c))
    for a in c:
        for b in sorted(edges.get(a, {})):
            if b in c:
                print(f"  {name(a)} -> {name(b)}  ({os.path.relpath(edges[a][b], src)})")
print(f"{crate}: {len(nodes)} modules (depth {depth}), {sum(len(e) for e in edges.values())} edges, {len(cycles)} cycle(s)")
sys.exit(1 if cycles else 0)
