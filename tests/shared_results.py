"""Results computed once per test run, shared by the pytest-xdist workers.

:func:`run_once` stores a JSON result in a directory that every worker of the
run can read, under a file lock (``fcntl.flock``): the first worker that asks
computes it, the others wait for it and read it.
"""
from __future__ import annotations

import contextlib
import fcntl
import json
import re
from pathlib import Path


@contextlib.contextmanager
def file_lock(path: Path, shared: bool = False):
    """A lock on the file ``path`` (made if missing), held in the block: exclusive,
    or with ``shared`` one that other shared holders may hold at the same time
    (and that an exclusive one waits for)."""
    with open(path, "a") as f:
        fcntl.flock(f, fcntl.LOCK_SH if shared else fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def run_once(directory: Path, key: str, compute):
    """``compute()``'s result, computed once for ``key`` in ``directory``.

    The result must be JSON (tuples come back as lists).  A ``compute`` that
    raises stores nothing, so the next caller computes again.
    """
    name = re.sub(r"[^\w.-]", "_", key)
    path = Path(directory) / f"{name}.json"
    with file_lock(Path(directory) / f"{name}.lock"):
        if path.exists():
            return json.loads(path.read_text(encoding="utf-8"))
        value = compute()
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(value), encoding="utf-8")
        tmp.replace(path)
        return value
