"""What every benchmark records beside its results, and how it writes them."""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path


def environment(device: bool = True) -> dict:
    """Versions, CPU count and load average, and (``device``) JAX's default device and the
    local device count (on a CPU, one device per core: ``sphjax._parallel``)."""
    import jax

    import sphjax

    out = (
        {
            "device": str(jax.devices()[0]),
            "platform": jax.default_backend(),
            "n_local_devices": len(jax.local_devices()),
        }
        if device
        else {}
    )
    return {
        **out,
        "jax_version": jax.__version__,
        "sphjax_version": sphjax.__version__,
        "python": platform.python_version(),
        "cpu_count": os.cpu_count(),
        "load_average": os.getloadavg(),
        "commit": source_commit(),
    }


def source_commit() -> str | None:
    """The git commit of the ``sphjax`` being measured (``+dirty`` with uncommitted changes),
    or None outside a git checkout."""
    import subprocess

    import sphjax

    where = Path(sphjax.__file__).resolve().parent
    try:
        head = subprocess.run(
            ["git", "-C", str(where), "rev-parse", "HEAD"], capture_output=True, text=True
        )
        if head.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
        ).stdout.strip()
        return head.stdout.strip() + ("+dirty" if dirty else "")
    except OSError:
        return None


def write_json(path, data: dict) -> None:
    """``data`` as indented JSON at ``path``."""
    Path(path).write_text(json.dumps(data, indent=2) + "\n")
