"""Test-session set-up: float64 is available (cases still choose their own dtype), and each
pytest-xdist worker uses one JAX CPU device.

sphjax declares one JAX CPU device per core (``sphjax._parallel``). With one xdist worker
per core, a worker splitting its pair sums over every core would compete with the others,
and a split program waits for its slowest device: each worker keeps one device instead.
``tests/test_parallel.py`` runs its split checks in a process of its own with two devices.
"""

import os

if int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) > 1:
    os.environ.setdefault("SPHJAX_CPU_DEVICES", "1")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)
