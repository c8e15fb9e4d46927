"""No panic from user data, through the Python API: every loader gets its seeds, mutations of
them and the inputs ``make fuzz`` grew (``target/fuzz-corpus``), and each ends in a value or a
``spherebody.Error``; a PanicException or any other exception fails the test."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "fuzz"))
import python_targets as pt  # noqa: E402

RUNS = int(os.environ.get("SPHEREBODY_FUZZ_PY_RUNS", "150"))


@pytest.mark.parametrize("name", sorted(pt.TARGETS))
def test_every_loader_ends_in_a_value_or_a_spherebody_error(name):
    seeds = pt.seeds(name)
    assert seeds, f"{name}: no seeds"
    rng = np.random.default_rng(sorted(pt.TARGETS).index(name))
    runs = RUNS // 10 if name == "c3d" else RUNS  # each C3D read is a child process
    inputs = seeds + [m for k in range(runs) for m in pt.mutations(seeds[k % len(seeds)], seeds[(7 * k) % len(seeds)], rng, 1)]
    for data in inputs:
        try:
            pt.check(name, data)
        except BaseException as e:  # PanicException is a BaseException
            if isinstance(e, (KeyboardInterrupt, SystemExit)):
                raise
            pytest.fail(f"{name}: {type(e).__name__}: {str(e)[:300]} on input {data[:200]!r}")
