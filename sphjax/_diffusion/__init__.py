"""Density-diffusion forms (delta-SPH), one file each, registered in ``DENSITY_DIFFUSION``."""

from ._base import DENSITY_DIFFUSION, DensityDiffusion, register
from .fourtakas import FOURTAKAS, Fourtakas
from .molteni import MOLTENI, Molteni

__all__ = [
    "DENSITY_DIFFUSION",
    "FOURTAKAS",
    "MOLTENI",
    "DensityDiffusion",
    "Fourtakas",
    "Molteni",
    "register",
]
