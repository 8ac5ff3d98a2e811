"""The host loop that drives a run chunk by chunk, shared by ``simulate`` and ``sweep``.

A chunk is a compiled program that advances a carry (state and neighbour list, for one run or a
vmapped batch) by ``size`` records. Between chunks the host:

- re-allocates the neighbour list when it overflowed, and redoes the chunk;
- stops at a blow-up, keeping the records up to the failing step;
- reports progress (simulated time, particle-steps per second);
- turns Ctrl-C into an "interrupted" result that keeps every finished chunk.

No I/O or Python runs inside a chunk: all of this happens between compiled calls.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable
from typing import Any


@dataclasses.dataclass
class ChunkLoop:
    """What the loop needs to know of one run (all callables run on the host).

    n_outputs: records to produce after the initial one; size: records per chunk;
    steps_per_output: time steps per record; output_dt: record interval [s]; t_end [s];
    particle_steps_per_step: particles advanced per time step (all members), for the rate.
    advance(carry) -> (new_carry, records): one chunk; overflowed(new_carry) -> bool;
    reallocate(carry) -> carry on a bigger neighbour list; failure(new_carry) -> None or
    (fail_step, reason); take(records, keep) -> the first ``keep`` records as NumPy;
    ready(carry): called before a chunk is timed (compile there); after_chunk(carry, done):
    called after each kept chunk (snapshots); label: prefix of the progress rate.
    """

    n_outputs: int
    size: int
    steps_per_output: int
    output_dt: float
    t_end: float
    particle_steps_per_step: int
    advance: Callable[[Any], tuple[Any, Any]]
    overflowed: Callable[[Any], bool]
    reallocate: Callable[[Any], Any]
    failure: Callable[[Any], tuple[int, str] | None]
    take: Callable[[Any, int], Any]
    ready: Callable[[Any], None] = lambda carry: None
    after_chunk: Callable[[Any, int], None] = lambda carry, done: None
    label: str = ""


@dataclasses.dataclass
class ChunkResult:
    """carry: the last good carry; records: one entry per kept chunk; status: "complete",
    "failed" or "interrupted"; reason: why it did not complete ("" if it did);
    n_reallocations; stepping_s: wall time of the kept chunks [s] (compilation excluded)."""

    carry: Any
    records: list
    status: str
    reason: str
    n_reallocations: int
    stepping_s: float


def run_chunks(loop: ChunkLoop, carry, progress: bool) -> ChunkResult:
    """Drive ``loop`` from ``carry`` until ``loop.n_outputs`` records, a blow-up or Ctrl-C."""
    records: list = []
    done, n_realloc, stepping_s = 0, 0, 0.0
    status, reason = "complete", ""
    bar = progress_bar(loop.t_end, progress)
    try:
        while done < loop.n_outputs:
            loop.ready(carry)
            t_chunk = time.perf_counter()
            new_carry, obs = loop.advance(carry)
            if loop.overflowed(new_carry):  # redo the chunk on a bigger list
                carry = loop.reallocate(carry)
                n_realloc += 1
                continue
            keep = min(loop.size, loop.n_outputs - done)
            failed = loop.failure(new_carry)
            if failed is not None:
                fail_step, reason = failed
                keep = min(keep, max(0, fail_step // loop.steps_per_output - done))
                status = "failed"
            records.append(loop.take(obs, keep))
            if failed is not None:
                break
            carry = new_carry
            done += keep
            loop.after_chunk(carry, done)
            elapsed = time.perf_counter() - t_chunk
            stepping_s += elapsed
            if bar is not None:
                bar.update(min(keep * loop.output_dt, bar.total - bar.n))
                rate = loop.particle_steps_per_step * keep * loop.steps_per_output / elapsed
                bar.set_postfix_str(f"{loop.label}{rate:.3g} particle-steps/s")
    except KeyboardInterrupt:
        status, reason = "interrupted", "interrupted by the user (KeyboardInterrupt)"
    finally:
        if bar is not None:
            bar.close()
    return ChunkResult(carry, records, status, reason, n_realloc, stepping_s)


def progress_bar(total: float, enabled: bool):
    """A tqdm bar of simulated time on stderr (None when disabled)."""
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(
        total=total,
        unit="s",
        unit_scale=False,
        desc="simulated time",
        file=sys.stderr,
        bar_format="{desc}: {n:.2f}/{total:.2f} s |{bar}| {elapsed}<{remaining} {postfix}",
    )


__all__ = ["ChunkLoop", "ChunkResult", "progress_bar", "run_chunks"]
