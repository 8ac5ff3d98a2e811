"""The engine's records equal those recorded at the commit in ``tests/data/pinned_records.txt``.

``tests/pinned_records.py`` computes them (tiny flume, the default case cut to 0.4 s, Adami
walls, Verlet, a 2 x 2 sweep, a float64 rollout's derivatives) in a fresh process, with the
dtypes users get. Equality is to 1e-6 of each record's largest magnitude: refactoring that
reorders floating-point sums may change the last bits, but no more.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
PINNED = HERE / "data" / "pinned_records.npz"
RTOL = 1e-6


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    out = tmp_path_factory.mktemp("pinned") / "records.npz"
    env = {k: v for k, v in os.environ.items() if k != "JAX_ENABLE_X64"}
    env.setdefault("SPHJAX_CPU_DEVICES", "1")
    subprocess.run([sys.executable, str(HERE / "pinned_records.py"), str(out)], check=True, env=env)
    with np.load(out) as new, np.load(PINNED) as old:
        return {k: new[k] for k in new.files}, {k: old[k] for k in old.files}


def test_the_same_records_are_computed(records):
    new, old = records
    assert sorted(new) == sorted(old)


@pytest.mark.parametrize("run", ["tiny", "default", "adami", "verlet", "sweep", "gradient"])
def test_records_equal_the_pinned_ones(records, run):
    new, old = records
    keys = [k for k in old if k.startswith(run + "/")]
    assert keys
    for key in keys:
        assert new[key].shape == old[key].shape, key
        assert new[key].dtype == old[key].dtype, key
        scale = float(np.max(np.abs(old[key]))) or 1.0
        np.testing.assert_allclose(new[key], old[key], rtol=0, atol=RTOL * scale, err_msg=key)
