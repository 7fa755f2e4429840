"""stochsep: stochastic store-separation analysis."""

__version__ = "0.1.0"
