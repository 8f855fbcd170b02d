"""`shipfe springing`: springing run from a CASE.toml, or the modes of a station-table beam.

    shipfe springing CASE.toml [--json OUT] [--plots DIR]
    shipfe springing --stations STATIONS.csv [--dry] -n N --json OUT
    python -m shipfe.cli.springing ...   (same arguments)
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

from ..errors import ShipfeError

__all__ = ["add_parser", "run", "main"]


def _configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("case", nargs="?", help="CASE.toml describing the beam (a station table or a 3D ship case), "
                   "speeds, headings and sea states")
    p.add_argument("--stations", metavar="STATIONS.csv", help="quick form: modes of a station-table beam")
    p.add_argument("--dry", action="store_true", help="quick form: dry (in vacuo) modes only")
    p.add_argument("-n", type=int, default=4, metavar="N", help="number of elastic modes (default 4)")
    p.add_argument("--rho", type=float, default=None, help="water density kg/m^3 (quick form; default 1025)")
    p.add_argument("--j-factors", default="none", choices=["none", "townsin", "lewis"],
                   help="3D correction of the added mass (quick form)")
    p.add_argument("--json", metavar="OUT", help="write the results as JSON")
    p.add_argument("--plots", metavar="DIR", help="write PNG figures into DIR (case form)")
    p.set_defaults(func=run)


def add_parser(subparsers) -> None:
    """Add the `springing` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser("springing", help="springing: Timoshenko floating beam in waves",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    _configure(p)


def _write_json(path: Path, data: dict, inputs: list[Path]) -> None:
    path = Path(path)
    for q in inputs:
        if q is not None and path.resolve() == Path(q).resolve():
            raise ShipfeError(f"refusing to overwrite the input file {q} with the JSON output")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=1)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def run(args) -> int:
    """Run the subcommand; returns the exit code (0 ok, 2 usage, 1 input/solver error)."""
    from ..springing.case import run_case, station_modes
    try:
        if args.stations:
            if args.case:
                print("shipfe springing: give either CASE.toml or --stations, not both", file=sys.stderr)
                return 2
            if args.n < 1:
                print("shipfe springing: -n must be >= 1", file=sys.stderr)
                return 2
            res = station_modes(args.stations, args.n, dry=args.dry,
                                rho=1025.0 if args.rho is None else args.rho, j_factors=args.j_factors)
            key = "dry_frequencies_rad_s" if args.dry else "wet_frequencies_rad_s"
            if args.dry:
                res.pop("wet_frequencies_rad_s", None)
            for lab, om in zip(res["mode_labels"], res[key]):
                print(f"{lab:>8s}  {om:10.4f} rad/s  {om / (2 * 3.141592653589793):8.4f} Hz")
            inputs = [Path(args.stations)]
        elif args.case:
            res = run_case(args.case, plots_dir=args.plots)
            for lab, om in zip(res["mode_labels"], res["wet_frequencies_rad_s"]):
                print(f"{lab:>8s}  wet {om:10.4f} rad/s")
            for st in res["statistics"]:
                tot = st["total"]
                if tot is not None:
                    print(f"{st['name']}: rms {tot['rms']:.4g} {st['unit']}, expected max {tot['expected_max']:.4g} {st['unit']}")
            inputs = [Path(args.case)]
        else:
            print("shipfe springing: give CASE.toml or --stations STATIONS.csv", file=sys.stderr)
            return 2
        if args.json:
            _write_json(Path(args.json), res, inputs)
        return 0
    except ShipfeError as exc:
        print(f"shipfe springing: error: {exc}", file=sys.stderr)
        return 1


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="shipfe springing", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    _configure(p)
    return run(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
