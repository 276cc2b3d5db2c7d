"""The command line, ``granular-column`` (pyproject.toml's ``[project.scripts]``).

``granular-column bead``: one bead, one command (:mod:`granular_column.report.bead`). For beads
of Young's modulus E, Poisson ratio nu, density rho and diameter d, whose restitution e was
measured at a relative speed u, kicked at an impact speed V: below which depth Table I's decay
law holds, and beyond which depth the contact losses take over, from the committed maps
(well under a second) or, with ``--verify``, also from direct runs of that bead::

    granular-column bead --youngs-modulus 2e11 --poisson-ratio 0.3 --density 7800 \\
        --diameter 0.01 --restitution 0.85 --restitution-speed 1 --impact-speed 0.001

Bad input (a ConfigError naming the key, the value and the allowed range) prints its message
on stderr and exits with status 2, before anything runs. Imports are lazy: the map's answer
loads neither numba nor the solvers (nor pandas).
"""

import argparse
import sys
from pathlib import Path

# the bead's inputs: flag, help (SI units)
BEAD_INPUTS = (
    ("youngs_modulus", "Young's modulus E of the beads, Pa (> 0)"),
    ("poisson_ratio", "Poisson ratio nu, in (-1, 0.5)"),
    ("density", "density rho, kg/m^3 (> 0)"),
    ("diameter", "bead diameter d, m (> 0)"),
    ("restitution", "coefficient of restitution e of two beads, in (0, 1)..."),
    ("restitution_speed", "...measured at this relative speed u, m/s (0 < u < 10)"),
    ("impact_speed", "impact speed V of the kick on the top bead, m/s (> 0)"),
)


class _Parser(argparse.ArgumentParser):
    """argparse's parser whose errors (a missing option, a value that is not a number) are one
    line on stderr, naming the option, and exit status 2: as a ConfigError's (no usage dump;
    ``--help`` gives it)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="granular-column",
        description="Impulse waves in a vertical column of heavy grains (Phys. Rev. E 66, 011307).",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="command", parser_class=_Parser)
    bead = commands.add_parser(
        "bead",
        help="below which depth Table I's decay law holds for your beads, beyond which the losses take over",
        description=(
            "For your beads and impact speed: below which depth Table I's decay law holds (the "
            "conservative column's validity map, 10^6 grains) and beyond which depth the contact "
            "losses take over (the loss map in epsilon, tau), with the loss depth's uncertainty. "
            "Depths in grains below the top, and in metres."
        ),
    )
    for key, text in BEAD_INPUTS:
        bead.add_argument(f"--{key.replace('_', '-')}", dest=key, type=float, required=True, help=text)
    bead.add_argument(
        "--tolerance",
        type=float,
        default=0.1,
        help="the loss depth's tolerance: the losses change the peak velocity by more than this "
        "(one of the loss map's, 0.01 or 0.1; default 0.1)",
    )
    bead.add_argument(
        "--law",
        default="kuwabara_kono",
        help="the contact-loss law: kuwabara_kono (the map's; default), or dashpot (with --verify only)",
    )
    bead.add_argument(
        "--results", default="results", help="the results folder holding the maps (default: results)"
    )
    bead.add_argument(
        "--verify",
        action="store_true",
        help="also run this bead directly (its damped column beside its conservative twin, and the "
        "conservative column against the exact linear one at 10^4 grains) and print both answers",
    )
    bead.add_argument(
        "--config",
        default=None,
        help="with --verify: the config.yaml whose nonlinear block the runs take (default: the one "
        "beside the results folder)",
    )
    return parser


def _scene(args):
    """The ``nonlinear`` block of the config the direct runs take."""
    from granular_column.errors import ConfigError

    path = Path(args.config) if args.config else Path(args.results).resolve().parent / "config.yaml"
    if not path.is_file():
        raise ConfigError(
            f"config={str(path)!r} is not a file: --verify needs the config.yaml to run the bead in"
        )
    try:
        import yaml
    except ImportError as err:
        raise ConfigError("--verify reads config.yaml with PyYAML: pip install pyyaml") from err
    config = yaml.safe_load(path.read_text())
    if not isinstance(config, dict) or "nonlinear" not in config:
        raise ConfigError(f"config={str(path)!r} has no nonlinear block")
    return config["nonlinear"]


def bead(args) -> int:
    from granular_column.report import bead as answer
    from granular_column.report.bead_maps import MAP_FILES, load_maps

    inputs = {key: getattr(args, key) for key, _ in BEAD_INPUTS}
    answer.check_inputs(**inputs, tolerance=args.tolerance, law=args.law, verify=args.verify)
    maps = load_maps(args.results)
    missing = [key for key in ("loss_map", "validity") if maps[key] is None]
    if missing and not args.verify:
        from granular_column.errors import ConfigError

        files = ", ".join("/".join((args.results, *MAP_FILES[key])) for key in missing)
        raise ConfigError(f"results={args.results!r}: no {files}; make the maps, or pass --verify")
    scene = _scene(args) if args.verify else None
    if args.verify:
        print("running the bead directly (--verify)...", file=sys.stderr, flush=True)
    result = answer.bead_answer(
        **inputs,
        loss_map=maps["loss_map"],
        validity=maps["validity"],
        shallow_validity=maps["shallow_validity"],
        tolerance=args.tolerance,
        law=args.law,
        verify=args.verify,
        scene=scene,
    )
    print(result.summary())
    return 0


def main(argv=None) -> int:
    """``granular-column``: returns the exit status (2 for bad input, its message on stderr)."""
    args = build_parser().parse_args(argv)
    from granular_column.errors import ConfigError

    try:
        return bead(args)
    except ConfigError as err:
        print(f"granular-column {args.command}: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
