"""The wavemaker: paddle signals, the regular wave's parameters, paddles and their envelope.

- ``signal``: general paddle signals (``Harmonics``, ``Sampled``, ``Sum``), PyTrees with
  displacement, velocity and acceleration in closed form;
- ``regular``: the regular wave (``WavemakerParams``, ``PaddleLaw``) as a signal, and the
  long-standing ``paddle_motion`` / ``paddle_acceleration``;
- ``paddle``: ``Piston`` and ``Flap``, ``motion(params, t) -> (dx, vx, ax)`` and how that
  scalar motion moves the particles, their transfer functions and envelopes; ``PADDLES``,
  the case file's ``wavemaker.kind`` -> class;
- ``transfer``: the transfer functions H/S of the piston and the flap (hinge at any height);
- ``envelope``: ``Envelope``, the static bounds that size the tank and the time step.

The wavemaker may use wave theory (``sphjax._theory``, for Madsen's term); theory does not
use the wavemaker.
"""

from .envelope import Envelope, regular_envelope
from .paddle import PADDLES, Flap, Piston
from .regular import (
    EXCURSION_TERMS,
    FIRST_ORDER,
    PaddleLaw,
    WavemakerParams,
    as_signal,
    paddle_acceleration,
    paddle_excursion,
    paddle_motion,
    regular_signal,
)
from .signal import Harmonics, Sampled, Sum
from .transfer import flap_transfer, piston_transfer, relative_depth

__all__ = [
    "EXCURSION_TERMS",
    "Envelope",
    "FIRST_ORDER",
    "Flap",
    "Harmonics",
    "PADDLES",
    "PaddleLaw",
    "Piston",
    "Sampled",
    "Sum",
    "WavemakerParams",
    "as_signal",
    "flap_transfer",
    "paddle_acceleration",
    "paddle_excursion",
    "paddle_motion",
    "piston_transfer",
    "regular_envelope",
    "regular_signal",
    "relative_depth",
]
