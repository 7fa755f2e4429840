"""stochsep: stochastic store-separation analysis.

Public API: :func:`load_config`, :func:`evaluate`, :func:`trajectory`, :func:`aircraft_flow`,
:class:`ConfigError`, :class:`InputError`.
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _dist_version
from typing import Any

from stochsep.config import load_config
from stochsep.errors import ConfigError, InputError, StochsepError


def __getattr__(name: str) -> Any:
    """``evaluate``, ``trajectory`` and ``aircraft_flow`` on first use: the import stays light.

    The numba engine is loaded only by the code that runs trajectories or evaluates the flow.
    """
    if name in ("evaluate", "trajectory"):
        from stochsep import engine

        return getattr(engine, name)
    if name == "aircraft_flow":
        from stochsep import flowfield

        return flowfield.aircraft_flow
    raise AttributeError(f"module 'stochsep' has no attribute {name!r}")


try:  # one version source: pyproject.toml, read from the installed distribution's metadata
    __version__: str = _dist_version("stochsep")
except PackageNotFoundError:  # imported from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "ConfigError",
    "InputError",
    "StochsepError",
    "__version__",
    "aircraft_flow",
    "evaluate",
    "load_config",
    "trajectory",
]
