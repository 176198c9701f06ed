"""``tests/shared_results.run_once``: one computation per key in a run,
whatever the number of processes that ask at once."""
from __future__ import annotations

import json
import multiprocessing
import time

import pytest

from shared_results import run_once


def _ask(directory, log, key):
    def compute():
        with open(log, "a") as f:           # one line per computation
            f.write("computed\n")
        time.sleep(0.3)                     # long enough for the others to ask meanwhile
        return {"pages": [1, 2], "key": key}

    return run_once(directory, key, compute)


def _worker(directory, log, key, out):
    out.put(_ask(directory, log, key))


def test_four_processes_asking_at_once_compute_once(tmp_path):
    # four processes ask for the same key together: one computes, three read
    log = tmp_path / "log"
    ctx = multiprocessing.get_context("fork")
    out = ctx.Queue()
    procs = [ctx.Process(target=_worker, args=(tmp_path, log, "visit-a/b", out))
             for _ in range(4)]
    for p in procs:
        p.start()
    results = [out.get(timeout=30) for _ in procs]
    for p in procs:
        p.join(timeout=30)
    assert log.read_text().count("computed") == 1
    assert results == [{"pages": [1, 2], "key": "visit-a/b"}] * 4


def test_each_key_is_computed_on_its_own(tmp_path):
    log = tmp_path / "log"
    assert _ask(tmp_path, log, "one")["key"] == "one"
    assert _ask(tmp_path, log, "two")["key"] == "two"
    assert _ask(tmp_path, log, "one")["key"] == "one"
    assert log.read_text().count("computed") == 2


def test_a_failed_computation_stores_nothing(tmp_path):
    def fail():
        raise RuntimeError("page did not load")

    with pytest.raises(RuntimeError):
        run_once(tmp_path, "k", fail)
    assert run_once(tmp_path, "k", lambda: [3]) == [3]
    assert json.loads((tmp_path / "k.json").read_text()) == [3]


def _try_lock(path, op):
    """Whether ``op`` (fcntl.LOCK_SH or LOCK_EX) is granted at once on a new open
    file description of ``path`` (flock locks of two descriptions conflict, also
    in one process)."""
    import fcntl
    with open(path, "a") as f:
        try:
            fcntl.flock(f, op | fcntl.LOCK_NB)
        except BlockingIOError:
            return False
        fcntl.flock(f, fcntl.LOCK_UN)
        return True


def test_a_shared_lock_admits_shared_holders_and_keeps_out_an_exclusive_one(tmp_path):
    import fcntl
    from shared_results import file_lock
    path = tmp_path / "machine-use.lock"
    with file_lock(path, shared=True):
        assert _try_lock(path, fcntl.LOCK_SH) is True
        assert _try_lock(path, fcntl.LOCK_EX) is False
    with file_lock(path):                    # exclusive: keeps out shared holders too
        assert _try_lock(path, fcntl.LOCK_SH) is False
    assert _try_lock(path, fcntl.LOCK_EX) is True
