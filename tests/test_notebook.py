"""The walkthrough notebook experiments/calibrate_and_sweep.ipynb runs end to end (small size)
and its physics is sensible: the calibration converges onto its target and the swept wave
heights grow with the stroke.

Slow (several minutes on a 2-core CPU: one forward run, a calibration of 2-3 differentiated
simulations and a 2 x 2 sweep): run with ``pytest -m slow tests/test_notebook.py``. The executed
notebook is kept as ``calibrate_and_sweep.ipynb`` in the test's ``tmp_path`` for inspection.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

import sphjax

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
kernelspec = pytest.importorskip("ipykernel.kernelspec")

NOTEBOOK = Path(__file__).resolve().parents[1] / "experiments" / "calibrate_and_sweep.ipynb"


def _summary(nb) -> dict:
    """The JSON line the notebook's last code cell prints to stdout."""
    last = [cell for cell in nb.cells if cell.cell_type == "code"][-1]
    text = "".join(
        out.get("text", "")
        for out in last.get("outputs", [])
        if out.get("output_type") == "stream" and out.get("name") == "stdout"
    )
    for line in reversed(text.splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    raise AssertionError(f"no JSON summary line in the last cell's stdout: {text!r}")


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """The notebook executed at the small size in a python3 kernel of this interpreter."""
    tmp = tmp_path_factory.mktemp("notebook")
    # A python3 kernel spec running sys.executable, found first on JUPYTER_PATH.
    kernels = tmp / "jupyter"
    kernelspec.write_kernel_spec(kernels / "kernels" / "python3")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("SPHJAX_NOTEBOOK_SIZE", "small")
        mp.setenv("JUPYTER_PATH", str(kernels))
        mp.setenv("MPLBACKEND", "Agg")
        nb = nbformat.read(NOTEBOOK, as_version=4)
        client = nbclient.NotebookClient(
            nb,
            timeout=900,
            kernel_name="python3",
            resources={"metadata": {"path": str(NOTEBOOK.parent)}},
        )
        try:
            client.execute()
        finally:
            nbformat.write(nb, tmp / NOTEBOOK.name)
    return nb


@pytest.mark.slow
def test_notebook_runs_without_errors(executed):
    for cell in executed.cells:
        if cell.cell_type == "code":
            assert not [o for o in cell.outputs if o.get("output_type") == "error"]
    # Every figure was rendered: forward run, calibration history, sweep.
    images = [
        o
        for cell in executed.cells
        if cell.cell_type == "code"
        for o in cell.outputs
        if "image/png" in o.get("data", {})
    ]
    assert len(images) == 3


@pytest.mark.slow
def test_notebook_calibration_converges_onto_the_target(executed):
    s = _summary(executed)
    assert s["size"] == "small"
    assert s["converged"] is True
    assert s["calibrated_height"] == pytest.approx(s["target"], rel=0.02)
    assert s["target"] == pytest.approx(0.9 * s["initial_height"], rel=1e-9)
    # A lower target needs a smaller stroke, found within max_iter = 5 simulations.
    assert 2 <= s["iterations"] <= 5
    assert s["calibrated_stroke"] < s["initial_stroke"]
    assert s["calibrated_stroke"] / s["initial_stroke"] == pytest.approx(0.9, abs=0.05)


@pytest.mark.slow
def test_notebook_sweep_heights_grow_with_the_stroke(executed):
    s = _summary(executed)
    strokes, periods = s["sweep_strokes"], s["sweep_periods"]
    assert strokes == sorted(strokes) and len(strokes) >= 2
    for period, heights in zip(periods, s["sweep_wave_height"], strict=True):
        assert all(math.isfinite(h) and h > 0 for h in heights), (period, heights)
        assert all(b > a for a, b in zip(heights, heights[1:], strict=False)), (period, heights)
        # Same order of magnitude as linear (Biesel) theory: damped, never amplified.
        for stroke, h in zip(strokes, heights, strict=True):
            ratio = h / float(sphjax.piston_height(stroke, period, s["depth"]))
            assert 0.3 < ratio < 1.1, (period, stroke, ratio)
