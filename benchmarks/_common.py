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
    }


def write_json(path, data: dict) -> None:
    """``data`` as indented JSON at ``path``."""
    Path(path).write_text(json.dumps(data, indent=2) + "\n")
