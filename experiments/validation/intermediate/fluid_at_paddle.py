"""Does the fluid follow the piston? The first fluid column's motion against the paddle's.

    python experiments/validation/intermediate/fluid_at_paddle.py RUN [RUN ...]

RUN is a stored validation run without its suffix (``OUT/runs/NAME``: the records
``NAME.nc`` with ``paddle_x``, and the snapshots ``NAME_snapshots.nc``). In each of eight depth
bands from the bed to the still-water level, the script takes the leftmost fluid particles
(about one column's worth: band height / dp of them) in every snapshot, and fits the first
harmonic at the wave period to their mean x and to the paddle position, after three periods.
It prints one JSON line per run: per band, the column's amplitude over the paddle's, its
phase lag [deg] and the mean gap between paddle face and column [dp]. A ratio of 1 with no lag
means the paddle's stroke reaches the fluid as asked; the top band also holds the moving free
surface (and a trough can uncover it), so it reads differently. It is a study, not a check;
the lines measured on the full regular-wave runs are in ``fluid_at_paddle.jsonl`` next to
this script.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import xarray as xr

from sphjax import first_harmonic

N_BANDS = 8
SETTLE_PERIODS = 3.0  # fit after this many periods [-]


def follow(run: str) -> dict:
    with xr.open_dataset(f"{run}.nc", engine="h5netcdf") as rec:
        rec = rec.load()
    with xr.open_dataset(f"{run}_snapshots.nc", engine="h5netcdf") as snaps:
        snaps = snaps.load()
    config = json.loads(rec.attrs["configuration"])
    period, dp = config["wavemaker"]["period"], config["tank"]["dp"]
    depth = config["tank"]["depth"]
    times = snaps.snapshot_time.values
    paddle = np.interp(times, rec.time.values, rec.paddle_x.values)
    fit = times >= SETTLE_PERIODS * period
    amp_p, phase_p, _ = first_harmonic(times[fit], paddle[fit], period)
    x, z = snaps.x.values, snaps.z.values
    edges = np.linspace(-depth, 0.0, N_BANDS + 1)
    bands = []
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        n_first = max(1, round((hi - lo) / dp))
        column = np.full(len(times), np.nan)
        for i in range(len(times)):
            near = np.sort(x[i][(z[i] >= lo) & (z[i] < hi) & (x[i] < paddle[i] + 6 * dp)])
            if len(near) >= n_first:
                column[i] = near[:n_first].mean()
        # A band the trough uncovers has too few particles in some snapshots: fit the rest.
        ok = fit & np.isfinite(column)
        amp, phase, _ = first_harmonic(times[ok], column[ok], period)
        gap = np.mean(column[ok] - paddle[ok])
        lag = (np.degrees(phase - phase_p) + 180.0) % 360.0 - 180.0
        bands.append(
            {
                "z": [round(float(lo), 4), round(float(hi), 4)],
                "amp_over_paddle": round(float(amp / amp_p), 4),
                "phase_lag_deg": round(float(lag), 2),
                "mean_gap_dp": round(float(gap / dp), 3),
                "n_snapshots": int(ok.sum()),
            }
        )
    return {
        "command": "python experiments/validation/intermediate/fluid_at_paddle.py RUN",
        "run": config["name"],
        "dp": dp,
        "paddle_amplitude_m": float(amp_p),
        "n_snapshots_fitted": int(fit.sum()),
        "bands": bands,
    }


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    for run in argv:
        print(json.dumps(follow(run)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
