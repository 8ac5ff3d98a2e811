"""Compare two source trees on one benchmark, interleaved: old, new, old, new, ...

This machine's speed drifts by 10-30 % over minutes, so two benchmark runs made one after the
other compare the machine as much as the code. Here each round runs the benchmark once from
each tree (in a fresh process, with that tree's own ``sphjax`` first on ``PYTHONPATH``) and
the ratio new / old is taken per round; the median ratio over the rounds is reported.

    python benchmarks/interleaved.py --old /tmp/base --new . --rounds 3 \\
        --json benchmarks/results/interleaved_throughput.json -- throughput.py --sizes 5000

The benchmark script is run from each tree's own ``benchmarks/`` folder, with the arguments
after ``--`` and ``--json <file>``; every result row with a ``particle_steps_per_s`` value is
matched across the trees by its other descriptive keys (size, dtype, mode, ...).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RATE = "particle_steps_per_s"
# Keys that describe a result row (matched across trees); the rest are measurements.
DESCRIPTIVE = (
    "n_target",
    "n_particles",
    "dtype",
    "integrator",
    "boundary",
    "mode",
    "adjoint",
    "steps_requested",
)


def commit_of(tree: Path) -> str:
    out = subprocess.run(
        ["git", "-C", str(tree), "rev-parse", "HEAD"], capture_output=True, text=True
    )
    dirty = subprocess.run(
        ["git", "-C", str(tree), "status", "--porcelain", "--untracked-files=no"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    return out.stdout.strip() + ("+dirty" if dirty else "")


def run_once(tree: Path, script: str, args: list[str], timeout: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "result.json"
        env = {**os.environ, "PYTHONPATH": str(tree)}
        cmd = [sys.executable, str(tree / "benchmarks" / script), *args, "--json", str(out)]
        t0 = time.perf_counter()
        proc = subprocess.run(
            cmd, cwd=tree, env=env, capture_output=True, text=True, timeout=timeout
        )
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            raise RuntimeError(f"{cmd} failed (rc {proc.returncode}):\n{proc.stderr[-3000:]}")
        return {"wall_s": wall, "result": json.loads(out.read_text())}


def rows_of(result: dict) -> dict:
    rows = result.get("results", [])
    out = {}
    for row in rows if isinstance(rows, list) else []:
        if isinstance(row, dict) and isinstance(row.get(RATE), int | float):
            key = tuple((k, row[k]) for k in DESCRIPTIVE if k in row)
            out[json.dumps(key)] = row[RATE]
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", type=Path, required=True, help="the baseline source tree")
    parser.add_argument("--new", type=Path, default=Path("."), help="the tree to compare")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=1800.0, help="per run [s]")
    parser.add_argument("--json", type=Path, help="write the comparison here")
    parser.add_argument("benchmark", nargs=argparse.REMAINDER, help="-- script.py [args]")
    args = parser.parse_args(argv)
    bench = [a for a in args.benchmark if a != "--"]
    if not bench:
        parser.error("give the benchmark after --, e.g. -- throughput.py --sizes 5000")
    script, bench_args = bench[0], bench[1:]
    trees = {"old": args.old.resolve(), "new": args.new.resolve()}
    rates: dict[str, list[dict]] = {"old": [], "new": []}
    for r in range(args.rounds):
        for name, tree in trees.items():
            res = run_once(tree, script, bench_args, args.timeout)
            rates[name].append(rows_of(res["result"]))
            print(f"round {r + 1} {name}: {rates[name][-1]} ({res['wall_s']:.0f} s)", flush=True)
    comparison = []
    for key in rates["new"][0]:
        pairs = [
            (o[key], n[key]) for o, n in zip(rates["old"], rates["new"], strict=True) if key in o
        ]
        ratios = [n / o for o, n in pairs]
        comparison.append(
            {
                "row": dict(json.loads(key)),
                "old_particle_steps_per_s": [o for o, _ in pairs],
                "new_particle_steps_per_s": [n for _, n in pairs],
                "ratios_new_over_old": ratios,
                "median_ratio": statistics.median(ratios) if ratios else None,
            }
        )
        print(f"{dict(json.loads(key))}: median new/old = {comparison[-1]['median_ratio']:.3f}")
    report = {
        "benchmark": script,
        "arguments": bench_args,
        "rounds": args.rounds,
        "old": {"tree": str(trees["old"]), "commit": commit_of(trees["old"])},
        "new": {"tree": str(trees["new"]), "commit": commit_of(trees["new"])},
        "cpu_count": os.cpu_count(),
        "load_average_end": os.getloadavg(),
        "comparison": comparison,
    }
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
