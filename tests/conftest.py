"""Test-session set-up: float64 is available (cases still choose their own dtype)."""

import jax

jax.config.update("jax_enable_x64", True)
