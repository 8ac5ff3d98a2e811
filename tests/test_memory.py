"""Memory of a gradient through several thousand steps stays bounded (checkpointed rollout).

Slow (a few minutes): reverse-mode value-and-gradient of the wave-height loss through 3000 steps
of a ~1.3k-particle flume, measured by benchmarks/gradient_cost.py in its own process. Bound:
peak RSS under 2 GiB (JAX and the set-up alone take ~0.7 GiB). Without checkpointing, storing
every step's pair residuals would need ~3000 x 1262 x 55 x ~40 floats = 33 GB.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "gradient_cost.py"


@pytest.mark.slow
def test_reverse_mode_memory_through_3000_steps(tmp_path):
    out = tmp_path / "gc.json"
    cmd = [sys.executable, str(BENCH), "--n", "1000", "--steps", "3000", "--modes", "reverse"]
    cmd += ["--repeats", "1", "--json", str(out)]
    subprocess.run(cmd, check=True, timeout=1800)
    result = json.loads(out.read_text())["results"][0]
    assert result["mode"] == "reverse" and result["steps"] >= 2900
    assert result["healthy"]
    assert result["peak_rss_kib"] * 1024 < 2 * 2**30
