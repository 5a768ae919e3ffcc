"""The import graphs of the package and the core stay free of new circles.

``tools/import_graph.py`` draws both graphs from the sources. One circle is known and listed
here to be removed (the core's align ↔ checks; the package has none left); the test fails on
any other circle, and also when a listed one is gone, so that the list only shrinks. A
planted circle checks that the finder sees one at all.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

KNOWN_PYTHON: set[frozenset[str]] = set()
KNOWN_RUST: set[frozenset[str]] = set()


def _tool():  # noqa: ANN202 - a module object
    path = ROOT / "tools" / "import_graph.py"
    spec = importlib.util.spec_from_file_location("import_graph", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["import_graph"] = module
    spec.loader.exec_module(module)
    return module


def test_no_new_python_circle() -> None:
    tool = _tool()
    found = {frozenset(c) for c in tool.circles(tool.python_graph())}
    assert found - KNOWN_PYTHON == set(), f"new import circle(s): {found - KNOWN_PYTHON}"
    assert KNOWN_PYTHON - found == set(), f"gone, drop from KNOWN_PYTHON: {KNOWN_PYTHON - found}"


def test_no_new_rust_circle() -> None:
    tool = _tool()
    found = {frozenset(c) for c in tool.circles(tool.rust_graph())}
    assert found - KNOWN_RUST == set(), f"new module circle(s): {found - KNOWN_RUST}"
    assert KNOWN_RUST - found == set(), f"gone, drop from KNOWN_RUST: {KNOWN_RUST - found}"


def test_readers_never_import_back_up() -> None:
    # The circle removed in this change: io is below the readers and must not reach up.
    tool = _tool()
    graph = tool.python_graph()
    assert not any(m.startswith("rotalign.readers") for m in graph["rotalign.io"])


def test_the_finder_sees_a_planted_circle() -> None:
    tool = _tool()
    planted = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert [sorted(c) for c in tool.circles(planted)] == [["a", "b", "c"]]
