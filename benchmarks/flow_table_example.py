"""Regenerate ``config/flow_table_example.csv``: the default horseshoe sampled as a flow table.

    .venv/bin/python benchmarks/flow_table_example.py [--out PATH]

The default configuration's wing (``aircraft.wing``, ``aircraft.door_station``) as one
horseshoe vortex (theory §4.4), sampled by :func:`stochsep.flowfield.sample_horseshoe_table`
over x_A in [-20, 2] m and z_A in [-6, 2] m from the door every 0.5 m (45 x 17 points, the
store's path and the tail inside) at the aircraft lift coefficients 0.7, 1.3 and 1.9 (the
default envelope's level-flight trim runs from 0.72 at 80 m/s to 1.83 at 50 m/s), written with
8 significant digits by :func:`stochsep.flowfield.write_flow_table`. The table reproduces the
horseshoe within the interpolation's error: at the tail's leading edge over 50-80 m/s within
about 0.07 m/s of its 3-4.5 m/s downwash, most of it from the linear interpolation in C_L.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

#: the grid (m from the door, aircraft axes) and the lift coefficients of the example
X = np.linspace(-20.0, 2.0, 45)
Z = np.linspace(-6.0, 2.0, 17)
CL = np.array([0.7, 1.3, 1.9])


def main() -> None:
    """Sample the default horseshoe on :data:`X`, :data:`Z`, :data:`CL` and write the table."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=ROOT / "config" / "flow_table_example.csv")
    a = ap.parse_args()

    from stochsep.flowfield import sample_horseshoe_table, write_flow_table

    table = sample_horseshoe_table(None, X, Z, CL)
    note = (
        "Sampled from the default configuration's horseshoe vortex (aircraft.wing,\n"
        "aircraft.door_station) by benchmarks/flow_table_example.py, which regenerates it."
    )
    path = write_flow_table(table, a.out, comment=note)
    print(f"{path}: {CL.size} x {X.size} x {Z.size} points, {path.stat().st_size} bytes")


if __name__ == "__main__":
    main()
