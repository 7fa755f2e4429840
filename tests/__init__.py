"""The stochsep test suite."""
