"""Draw the module import graph of the Python package and the Rust core, and find its circles.

Usage::

    python tools/import_graph.py            # both graphs, then every circle
    python tools/import_graph.py --check    # exit 1 if any circle exists

Python: every ``import``/``from ... import`` of a ``rotalign`` module inside
``python/rotalign`` (top-level and inside functions alike: a lazy import still ties the two
modules together), with a package ``__init__`` counted as its own node. Rust: every
``crate::a::...`` path in ``crates/rotalign-core/src`` (``use`` lines and inline paths), drawn
between top-level modules of the crate (``align/fine.rs`` belongs to ``align``), and between the
submodules of one module through ``super::``. A circle is a strongly connected component of more
than one node (Tarjan's algorithm).
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PY_ROOT = ROOT / "python"
RS_ROOT = ROOT / "crates" / "rotalign-core" / "src"

Graph = dict[str, set[str]]


def _py_module_name(path: Path) -> str:
    rel = path.relative_to(PY_ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _resolve_relative(module: str, is_package: bool, level: int, name: str | None) -> str:
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def python_graph() -> Graph:
    """Return the ``rotalign`` package's module graph (module -> modules it imports)."""
    files = sorted((PY_ROOT / "rotalign").rglob("*.py"))
    modules = {_py_module_name(f): f for f in files}
    # The compiled extension is known by its stub; it imports nothing of the package.
    stubs = {_py_module_name(f) for f in (PY_ROOT / "rotalign").rglob("*.pyi")} - set(modules)
    graph: Graph = {m: set() for m in modules}
    graph.update({m: set() for m in stubs})

    def known(target: str) -> str | None:
        # ``from rotalign.a import b`` names module ``rotalign.a.b`` when that exists.
        while target and target not in graph:
            target = target.rpartition(".")[0]
        return target or None

    for mod, path in modules.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        is_package = path.name == "__init__.py"
        for node in ast.walk(tree):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = (
                    _resolve_relative(mod, is_package, node.level, node.module)
                    if node.level
                    else (node.module or "")
                )
                targets = [f"{base}.{a.name}" for a in node.names] or [base]
            for t in targets:
                if not t.startswith("rotalign"):
                    continue
                hit = known(t)
                if hit and hit != mod:
                    graph[mod].add(hit)
    return graph


_CRATE_PATH = re.compile(r"\bcrate::([a-z_][a-z0-9_]*)")
_SUPER_PATH = re.compile(r"\bsuper::([a-z_][a-z0-9_]*)")
_COMMENT = re.compile(r"//.*")


def _rs_module(path: Path) -> str:
    rel = path.relative_to(RS_ROOT).with_suffix("")
    return "::".join(rel.parts)


def rust_graph() -> Graph:
    """Return the core crate's module graph between top-level modules (and sibling submodules)."""
    files = sorted(RS_ROOT.rglob("*.rs"))
    graph: Graph = {}
    top_modules = {_rs_module(f).split("::")[0] for f in files} - {"lib"}
    for f in files:
        mod = _rs_module(f)
        if mod == "lib":
            continue
        top = mod.split("::")[0]
        graph.setdefault(top, set())
        text = "\n".join(_COMMENT.sub("", line) for line in f.read_text().splitlines())
        # Tests inside a module may reach anywhere; they do not make a dependency of the library.
        text = text.split("#[cfg(test)]")[0]
        for target in _CRATE_PATH.findall(text):
            if target in top_modules and target != top:
                graph[top].add(target)
        parent = mod.rpartition("::")[0]
        if parent:
            for sibling in _SUPER_PATH.findall(text):
                node = f"{parent}::{sibling}"
                if (RS_ROOT / Path(*node.split("::"))).with_suffix(".rs").exists():
                    graph.setdefault(mod, set()).add(node)
    return graph


def circles(graph: Graph) -> list[list[str]]:
    """Return the strongly connected components of more than one node, each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    out: list[list[str]] = []
    counter = 0
    sys.setrecursionlimit(10_000)

    def visit(v: str) -> None:
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def _print_graph(title: str, graph: Graph, comps: Iterable[list[str]]) -> None:
    print(f"# {title}")
    for mod in sorted(graph):
        deps = ", ".join(sorted(graph[mod])) or "-"
        print(f"{mod} -> {deps}")
    comps = list(comps)
    print(f"circles: {len(comps)}")
    for c in comps:
        print("  " + " <-> ".join(c))
    print()


def main(argv: list[str] | None = None) -> int:
    """Print both graphs and their circles; with ``--check``, exit 1 when a circle exists."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only report circles; exit 1 if any")
    args = parser.parse_args(argv)
    found = 0
    for title, graph in (("python/rotalign", python_graph()), ("rotalign-core", rust_graph())):
        comps = circles(graph)
        found += len(comps)
        if args.check:
            for c in comps:
                print(f"{title}: import circle: {' <-> '.join(c)}")
        else:
            _print_graph(title, graph, comps)
    return 1 if (args.check and found) else 0


if __name__ == "__main__":
    sys.exit(main())
