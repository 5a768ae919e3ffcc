"""The import graphs of the package and the core stay free of new circles.

``tools/import_graph.py`` draws both graphs from the sources. Neither has a circle left (the
lists of known ones below are empty); the test fails on any circle not listed, and also when a
listed one is gone, so that the lists only shrink. A planted circle checks that the finder
sees one at all.
"""

from __future__ import annotations

from types import ModuleType

from conftest import load_script

KNOWN_PYTHON: set[frozenset[str]] = set()
KNOWN_RUST: set[frozenset[str]] = set()


def _tool() -> ModuleType:
    return load_script("tools/import_graph.py")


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
