"""The compiled numba core: the trajectory kernel, the gust generator and the random streams."""
