"""stochsep: stochastic store-separation analysis.

Public API: :func:`load_config`, :func:`evaluate`, :func:`trajectory`, :class:`ConfigError`,
:class:`InputError`.
"""

from typing import Any

from stochsep.config import load_config
from stochsep.errors import ConfigError, InputError, StochsepError


def __getattr__(name: str) -> Any:
    """``evaluate`` and ``trajectory`` on first use: importing the package stays light
    (the numba engine is loaded only by the code that runs trajectories)."""
    if name in ("evaluate", "trajectory"):
        from stochsep import engine

        return getattr(engine, name)
    raise AttributeError(f"module 'stochsep' has no attribute {name!r}")


__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "InputError",
    "StochsepError",
    "__version__",
    "evaluate",
    "load_config",
    "trajectory",
]
