"""Command line: ``stochsep evaluate``, ``stochsep trajectory`` and ``stochsep --version``.

Any bad input ends with exit status 2 and one line on standard error naming the field; no
output file is left behind (outputs are written to a temporary file and renamed).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import NoReturn

from stochsep.errors import StochsepError

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2
        sys.stderr.write(f"stochsep: error: {message}\n")
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    from stochsep import __version__

    p = _Parser(prog="stochsep", description="Stochastic store-separation analysis.")
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ev = sub.add_parser("evaluate", help="integrate every sample of a NetCDF samples file")
    ev.add_argument("samples", help="samples NetCDF (dimension 'sample'; theory §10.2)")
    ev.add_argument("--config", help="study config YAML (defaults if omitted)")
    ev.add_argument("-o", "--output", required=True, help="output NetCDF (evaluations)")
    ev.add_argument("--threads", type=int, default=None, help="numba threads")
    ev.add_argument("--progress", action="store_true", help="show a progress bar")

    tr = sub.add_parser("trajectory", help="one release: time history and optional plot")
    tr.add_argument("--config", help="study config YAML (defaults if omitted)")
    tr.add_argument("--mass", type=float, required=True, help="store mass (kg)")
    tr.add_argument("--length", type=float, required=True, help="store length (m)")
    tr.add_argument("--diameter", type=float, required=True, help="store diameter (m)")
    tr.add_argument("--airspeed", type=float, required=True, help="true airspeed (m/s)")
    tr.add_argument("--alpha", type=float, required=True, help="store angle of attack (degree)")
    tr.add_argument("--turbulence", default="none", help="none, weak, moderate or strong")
    tr.add_argument("--seed", type=int, default=0, help="random-stream seed")
    tr.add_argument("--sample", type=int, default=0, help="sample index of the random stream")
    tr.add_argument("-o", "--output", help="write the time history as NetCDF")
    tr.add_argument(
        "--plot",
        help="write a PNG/SVG of the path relative to the aircraft (and, with aero.hold free, "
        "the attitude over time)",
    )
    return p


def _evaluate(args: argparse.Namespace) -> None:
    from stochsep.config import load_config
    from stochsep.engine import evaluate
    from stochsep.io import open_dataset, write_netcdf

    cfg = load_config(args.config)
    samples = open_dataset(args.samples, what="samples")
    out = evaluate(samples, cfg, threads=args.threads, progress=args.progress)
    write_netcdf(out, args.output)
    n = out.sizes["sample"]
    print(
        f"{n} trajectories, {int(out['impact'].sum())} impacts "
        f"({100.0 * float(out['impact'].mean()) if n else 0.0:.2f} %) -> {args.output}"
    )


def _trajectory(args: argparse.Namespace) -> None:
    from stochsep.engine import trajectory
    from stochsep.io import write_netcdf

    tr = trajectory(
        args.config,
        mass=args.mass,
        length=args.length,
        diameter=args.diameter,
        airspeed=args.airspeed,
        alpha=args.alpha,
        turbulence=args.turbulence,
        seed=args.seed,
        sample=args.sample,
    )
    a = tr.attrs
    print(
        f"impact={bool(a['impact'])} min_clearance={a['min_clearance']:.4f} m "
        f"t_closest={a['t_closest']:.3f} s x_closest={a['x_closest']:.3f} m "
        f"z_closest={a['z_closest']:.3f} m t_end={a['t_end']:.3f} s "
        f"pitch_attitude={a['pitch_attitude_deg']:.2f} deg"
        + (f" trim_cl={a['trim_cl']:.3f} flyable={bool(a['flyable'])}" if "trim_cl" in a else "")
        + (f" theta_closest={a['theta_closest_deg']:.2f} deg" if "theta_closest_deg" in a else "")
    )
    if args.output:
        write_netcdf(tr, args.output)
    if args.plot:
        from stochsep.plots import plot_release, save_figure

        save_figure(plot_release(tr, title="store path relative to the aircraft"), args.plot)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``stochsep`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "evaluate":
            _evaluate(args)
        else:
            _trajectory(args)
    except StochsepError as exc:
        sys.stderr.write(f"stochsep: error: {exc}\n")
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
