"""Exceptions raised at stochsep's public boundary."""

from __future__ import annotations


class StochsepError(Exception):
    """Base class of every error stochsep raises on purpose."""


class ConfigError(StochsepError, ValueError):
    """A configuration value is missing, of the wrong type or out of range.

    The message names the key (dotted path), the bad value and what is allowed.
    """


class InputError(StochsepError, ValueError):
    """A sample or argument is invalid (missing variable, NaN, out of range).

    The message names the variable and, for arrays, the first bad sample index.
    """
