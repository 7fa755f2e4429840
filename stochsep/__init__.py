"""stochsep: stochastic store-separation analysis.

Public API: :func:`load_config`, :func:`evaluate`, :func:`trajectory`, :class:`ConfigError`,
:class:`InputError`.
"""

from stochsep.config import load_config
from stochsep.engine import evaluate, trajectory
from stochsep.errors import ConfigError, InputError, StochsepError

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
