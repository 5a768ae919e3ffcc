"""The sweep's progress bar: runs done, running and failed, and the time remaining.

API
---
sweep_progress(console, title) -> context manager yielding a ``progress(counts)`` callback
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from rotalign.sweep.engine import Counts

__all__ = ["sweep_progress"]


@contextmanager
def sweep_progress(console: Console, title: str) -> Iterator[Callable[[Counts], None]]:
    """Show a bar on ``console`` while the block runs; yield the callback that updates it."""
    with Progress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} runs done"),
        TextColumn("{task.fields[running]} running"),
        TextColumn("{task.fields[failed]} failed"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    ) as bar:
        task = bar.add_task(title, total=None, running=0, failed=0)

        def update(c: Counts) -> None:
            bar.update(task, completed=c.done, total=c.total, running=c.running, failed=c.failed)

        yield update
