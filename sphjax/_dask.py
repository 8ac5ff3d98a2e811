"""A sweep's members spread over a Dask cluster: each task runs the local vmapped batch of
some members (``sphjax._batch.run_batch``) in a worker, with the case's own static set-up,
and the parts are joined into one set of records and run facts."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np

from ._batch import run_batch
from ._config import Case
from ._engine import progress_bar

__all__ = ["run_dask"]

DASK_HINT = "pip install sphjax[dask]"


def _member_task(case_json: str, periods, strokes, labels, overrides=None) -> dict:
    """A Dask task: the local vmapped sweep of some members (NumPy results)."""
    case = Case.from_dict(json.loads(case_json))
    return run_batch(case, periods, strokes, labels=labels, progress=False, overrides=overrides)


def run_dask(
    case,
    periods,
    strokes,
    *,
    labels,
    client,
    per_task,
    progress,
    overrides=None,
):
    """Run the members (``periods``/``strokes``, or ``overrides``: see ``run_batch``) in
    tasks of ``per_task`` members on the ``client``'s workers and join the parts."""
    try:
        import distributed
    except ImportError as error:
        raise ImportError(
            f"scheduler = 'dask' needs dask.distributed, which is not installed: {DASK_HINT}"
        ) from error
    if client is None:
        try:
            client = distributed.default_client()
        except ValueError:
            raise ValueError(
                "client = None: scheduler = 'dask' needs a dask.distributed.Client "
                "(pass client=..., or create one first)"
            ) from None
    n_members = len(periods) if overrides is None else len(overrides)
    n_workers = max(1, len(client.nthreads()))
    if per_task is None:
        per_task = math.ceil(n_members / n_workers)
    case_json = case.to_json(resolved=False)
    futures = []
    starts = range(0, n_members, per_task)
    for a in starts:
        sl = slice(a, a + per_task)
        futures.append(
            client.submit(
                _member_task,
                case_json,
                None if periods is None else list(periods[sl]),
                None if strokes is None else list(strokes[sl]),
                list(labels[sl]),
                None if overrides is None else list(overrides[sl]),
                pure=False,
            )
        )
    bar = progress_bar(n_members, progress, "sweep members", "{n}/{total} members")
    sizes = {f.key: len(labels[a : a + per_task]) for f, a in zip(futures, starts, strict=True)}
    try:
        for future in distributed.as_completed(futures):
            if future.status == "error":
                future.result()  # re-raises the task's error here
            if bar is not None:
                bar.update(sizes[future.key])
        parts = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        if bar is not None:
            bar.close()
    n_records = min(len(p["times"]) for p in parts)
    records = {
        k: np.concatenate([p["records"][k][:, :n_records] for p in parts])
        for k in parts[0]["records"]
    }
    facts = [p["facts"] for p in parts]
    merged = {}
    failed = [i for i, f in enumerate(facts) if f.status != "complete"]
    if failed:  # the task that stopped first, and its member counted over the tasks
        first = min(failed, key=lambda i: len(parts[i]["times"]))
        offset = sum(f.n_members for f in facts[:first])
        merged.update(
            complete=False,
            status=facts[first].status,
            status_reason=facts[first].status_reason,
            failed_member=offset + facts[first].failed_member,
        )
    facts = dataclasses.replace(
        facts[0],
        **merged,
        compile_time_s=max(f.compile_time_s for f in facts),
        neighbor_capacity=max(f.neighbor_capacity for f in facts),
        neighbor_reallocations=sum(f.neighbor_reallocations for f in facts),
        n_steps=(n_records - 1) * facts[0].steps_per_output,
        n_members=n_members,
        n_escaped=sum(f.n_escaped for f in facts),
        n_tasks=len(parts),
        n_workers=n_workers,
        members_per_task=per_task,
    )
    return {"times": parts[0]["times"][:n_records], "records": records, "facts": facts}
