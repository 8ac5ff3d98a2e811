"""The facts of a forward run (single or a batch of members) and its blow-up message.

``RunFacts`` is the typed record the engine returns; read as a mapping it gives the facts by
their attribute names, and ``attrs()`` gives the attributes of the run's Dataset (booleans as
0/1 for NetCDF). A field left None does not apply to the run (a batch's fields for a single
run) and is not an attribute.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from typing import Any

from ._output import _attr

STATUSES = ("complete", "failed", "interrupted")
INTERRUPTED = "interrupted by the user (KeyboardInterrupt)"


def blow_up_message(fail_step: int, dt: float, reason: str, member: str | None = None) -> str:
    """The message of a run that blew up at step ``fail_step`` (time step ``dt`` [s]) for
    ``reason``; ``member``: the label of the failing member of a batch, None for one run."""
    message = f"blow-up at t = {fail_step * dt:.4f} s (step {fail_step}): {reason}"
    return message if member is None else f"sweep member {member}: {message}"


@dataclasses.dataclass(frozen=True, kw_only=True)
class RunFacts(Mapping):
    """What a run did. Times in seconds, rates per second; counts are plain ints.

    complete: reached ``run.t_end``; status: one of ``STATUSES``; status_reason: why it did not
    complete ("" if it did), e.g. ``blow_up_message``'s text; failed_member: a batch's first
    failing member (its index, -1 if none); n_members: the members of a batch; n_particles,
    n_fluid, n_boundary: particles of one member; n_steps: time steps of the kept records; dt:
    time step [s] (the mean of a variable-step run); time_step, dt_min, dt_mean: a variable-step
    run's rule ("variable"), smallest and mean step [s]; steps_per_output: time steps per record
    (batches); wall_time_s: whole run [s]; compile_time_s: compiling the chunks [s];
    stepping_time_s: running the kept chunks [s]; particle_steps_per_s: particles advanced per
    second of stepping, all members; neighbor_capacity: neighbours stored per particle at the
    end; pair_block: particles per block of the pair sums; row_devices: devices the pair sums of
    one member are split over; neighbor_reallocations: lists re-allocated after an overflow;
    n_devices: devices a batch is sharded over; n_escaped: particles that left the domain, all
    members; h_m: smoothing length [m]; c0_m_s: speed of sound [m/s]; versions: (name, version)
    pairs of the software and device (batches); scheduler: "local" or "dask" (sweeps); n_tasks,
    n_workers, members_per_task: a Dask sweep's split.
    """

    complete: bool
    status: str
    status_reason: str
    failed_member: int | None = None
    n_members: int | None = None
    n_particles: int
    n_fluid: int
    n_boundary: int
    n_steps: int
    dt: float
    time_step: str | None = None
    dt_min: float | None = None
    dt_mean: float | None = None
    steps_per_output: int | None = None
    wall_time_s: float
    compile_time_s: float
    stepping_time_s: float
    particle_steps_per_s: float
    neighbor_capacity: int
    pair_block: int
    row_devices: int
    neighbor_reallocations: int
    n_devices: int | None = None
    n_escaped: int
    h_m: float
    c0_m_s: float
    versions: tuple[tuple[str, str], ...] | None = None
    scheduler: str | None = None
    n_tasks: int | None = None
    n_workers: int | None = None
    members_per_task: int | None = None

    def as_dict(self) -> dict[str, Any]:
        """The facts that apply, by attribute name, in field order (versions flattened)."""
        out: dict[str, Any] = {}
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if value is None:
                continue
            if field.name == "versions":
                out.update(value)
            else:
                out[field.name] = value
        return out

    def attrs(self) -> dict[str, Any]:
        """The run's Dataset attributes (NetCDF-safe: booleans as 0/1)."""
        return {k: _attr(v) for k, v in self.as_dict().items()}

    @classmethod
    def from_attrs(cls, attrs: Mapping[str, Any], versions: tuple[str, ...] = ()) -> RunFacts:
        """The facts stored in a Dataset's attributes ``attrs`` (as ``attrs()`` wrote them);
        ``versions``: the keys of ``versions`` to read back (a single run's Dataset holds them
        too, though they are none of its facts)."""
        kwargs: dict[str, Any] = {}
        for field in dataclasses.fields(cls):
            if field.name in attrs:
                cast = _CASTS[str(field.type).split(" | ")[0]]
                kwargs[field.name] = cast(attrs[field.name])
        found = tuple((k, str(attrs[k])) for k in versions if k in attrs)
        return cls(**kwargs, versions=found or None)

    # Read as a mapping, the facts are those of ``as_dict`` (``facts["status"]``).
    def __getitem__(self, key: str) -> Any:
        return self.as_dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.as_dict())

    def __len__(self) -> int:
        return len(self.as_dict())


_CASTS = {"bool": bool, "int": int, "float": float, "str": str}

__all__ = ["INTERRUPTED", "STATUSES", "RunFacts", "blow_up_message"]
