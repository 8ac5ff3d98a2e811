"""Reflection coefficient of the damping zone: Kr (``sphjax.reflection``, three gauges) of a
small flume with and without a zone, for zone lengths and strengths.

    python benchmarks/damping_kr.py [--json OUT.json] [--lengths 1.0,1.5] [--strengths 10]
                                    [--dp 0.025] [--t-end 15]

The flume of tests/test_damping.py: depth 0.2 m, T = 1 s (L = 1.21 m), H = 0.04 m, gauges at
1.0 m, + 0.1 L and + 0.27 L, the zone from 1.5 m over ``length`` wavelengths to the end wall;
"none" is the same tank (1.5 m + 1.5 L) without the zone. Kr is measured from when the
waves reflected at the end are steady at the gauges to t_end.
"""

from __future__ import annotations

import argparse
import json
import time

import sphjax

DEPTH, PERIOD, HEIGHT = 0.2, 1.0, 0.04
L = float(sphjax.wavelength(PERIOD, DEPTH))
GAUGES = [1.0, round(1.0 + 0.1 * L, 4), round(1.0 + 0.27 * L, 4)]
START = 1.5


def flume(zone_wavelengths: float | None, strength: float | None, dp: float, t_end: float,
          tank_wavelengths: float = 1.5):  # fmt: skip
    zone_len = tank_wavelengths if zone_wavelengths is None else zone_wavelengths
    data = {
        "name": "damping_kr",
        "tank": {"length": round(START + zone_len * L, 4), "depth": DEPTH, "dp": dp},
        "wavemaker": {"period": PERIOD, "height": HEIGHT, "ramp_periods": 2.0},
        "gauges": {"x": GAUGES},
        "run": {"t_end": t_end, "output_dt": 0.02, "progress": False},
    }
    if zone_wavelengths is not None:
        data["damping"] = {"start": START}
        if strength is not None:
            data["damping"]["strength"] = strength
    return sphjax.Case.from_dict(data)


def measure(case) -> dict:
    t0 = time.perf_counter()
    ds = sphjax.run(case)
    wall = time.perf_counter() - t0
    r = sphjax.reflection(ds, GAUGES)
    return {
        "tank_length_m": case.tank.length,
        "zone": None if case.damping is None else case.damping._to_dict(),
        "kr": float(r.kr),
        "height_incident_m": float(r.height_incident),
        "height_reflected_m": float(r.height_reflected),
        "window_s": r.attrs["window"],
        "wall_s": wall,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json")
    ap.add_argument("--lengths", default="1.0,1.5", help="zone lengths [wavelengths]; none too")
    ap.add_argument("--strengths", default="10")
    ap.add_argument("--dp", type=float, default=0.025)
    ap.add_argument("--t-end", type=float, default=15.0)
    args = ap.parse_args(argv)
    rows = []
    for item in args.lengths.split(","):
        lengths = None if item == "none" else float(item)
        strengths = [None] if lengths is None else [float(s) for s in args.strengths.split(",")]
        for s in strengths:
            row = {"zone_wavelengths": lengths, "strength": s,
                   **measure(flume(lengths, s, args.dp, args.t_end))}  # fmt: skip
            print(json.dumps(row), flush=True)
            rows.append(row)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"wavelength_m": L, "gauges_m": GAUGES, "runs": rows}, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
