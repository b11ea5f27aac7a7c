"""slewsway in Python: a payload swinging on its cable while a crane boom slews.

The exact spherical pendulum with a moving pivot (and the hook block, the
wind, hoisting, trolley travel, driven booms) from slewsway's Rust core:

* :func:`simulate` -- the motion as numpy arrays named as ``slewsway simulate``'s
  CSV columns, bit for bit; a built-in controller by name or your own
  Python callable in the loop;
* :func:`info`, :func:`shaping`, :func:`sweep` -- ``info --json`` as a dict,
  the shaping and sweep CSVs as arrays;
* :func:`render` -- a frame of the headless renderer as an (H, W, 3) uint8 array;
* :func:`study` -- a function mapped over a grid through any
  ``concurrent.futures.Executor`` (a process pool, Dask's, Ray's);
* ``gymnasium.make("slewsway/SlewingCrane-v0")`` and its native vector
  environment (``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``),
  registered on import when Gymnasium is installed.

Keywords are the parameter table's keys (``radius``, ``length``, ``hoist_to``,
``wind_speed``, ...; :func:`parameters` lists them with their ranges); a bad
value raises ``ValueError`` with the sentence the command line prints, an
unknown keyword ``TypeError``.
"""

from ._core import (
    CSV_COLUMNS,
    OBSERVATION,
    info,
    parameters,
    presets,
    render,
    shaping,
    simulate,
    sweep,
)
from .study import study

__all__ = [
    "CSV_COLUMNS",
    "OBSERVATION",
    "info",
    "parameters",
    "presets",
    "render",
    "shaping",
    "simulate",
    "study",
    "sweep",
]

ENV_ID = "slewsway/SlewingCrane-v0"


def _register():
    try:
        import gymnasium
    except ImportError:  # Gymnasium is optional: the core works without it.
        return
    if ENV_ID in gymnasium.registry:
        return
    gymnasium.register(
        id=ENV_ID,
        entry_point="slewsway.env:SlewingCraneEnv",
        vector_entry_point="slewsway.env:SlewingCraneVectorEnv",
    )


_register()
