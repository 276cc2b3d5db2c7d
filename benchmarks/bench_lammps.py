"""LAMMPS against the project on the same column: cost per grain-step, and agreement.

The column of granular_column.models.lammps (10 mm steel beads on a frozen bead, gravity, the top bead
kicked at V = epsilon Delta_1 / T; LAMMPS's pair_style gran/hertz/history, serial) with
N = 10^4 beads, 2000 steps of dt = 0.1 T (half the verlet bound), epsilon = 1000, one core:
this process is pinned to it and LAMMPS, its child, inherits the pinning. Costs, median of 3:

- LAMMPS: its "Loop time" (the run loop; the setup is not in it), one dump at the end;
- the project: the wall time of simulate(..., "verlet", window=False) (the whole column,
  started from LAMMPS's rounded static state) and window=True (the active window, from the
  exact static state: the window needs grains at rest), 10 outputs, after a warm-up run.

ns per grain-step is over N x steps for all three (the windowed run computes fewer grains; its
own count is printed too). Agreement: max |w'_project - w'_LAMMPS| over the grains at the end,
in units of V (the same step, so rounding only).

A second table does the same for the damped column (10 mm steel with config.yaml's steel
restitution at its impact speed; granular_column.models.lammps):
LAMMPS's pair_style granular (hertz/material, damping viscoelastic, limit_damping) against
the project's damped law (velocity Verlet with the damping at the half-step velocity in both
codes). ``--no-damped`` skips it. Each run appends a record (benchmarks/results/lammps/).

    python -m benchmarks.bench_lammps [--grains 10000] [--steps 2000] [--dt 0.1]
                                     [--epsilon 1000] [--repeats 3] [--cpu 0] [--no-damped]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import re
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

from granular_column import HertzColumn, stable_dt
from granular_column.models.beads import STEEL_10MM, bead, bead_units
from granular_column.models.lammps import LammpsColumn, lammps_binary
from granular_column.models.restitution import damping_for_restitution

STEEL = bead_units(**STEEL_10MM)
# the damped table's A (s): the config's steel (its restitution at its impact speed)
_config = yaml.safe_load(_common.CONFIG.read_text())
_steel = bead(_config["materials"]["steel"], _config["restitution"]["steel"])
STEEL_DAMPING = damping_for_restitution(
    _steel["restitution"], _steel["impact_speed"], STEEL.stiffness, STEEL.mass / 2
)


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--grains", type=int, default=10_000)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--dt", type=float, default=0.1, help="step, units of T")
    parser.add_argument("--epsilon", type=float, default=1000.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-damped", action="store_true", help="skip the damped column's table")
    args = parser.parse_args()
    binary = lammps_binary()
    if binary is None:
        sys.exit("no LAMMPS binary (lmp) on PATH; Debian: apt-get install lammps")
    record = _common.start("lammps", args)
    cpu = record.data["machine"]["affinity"]
    compare(args, binary, cpu, 0.0, record, "undamped")
    if not args.no_damped:
        print()
        compare(args, binary, cpu, STEEL_DAMPING, record, "damped")
    _common.finish(record, args)


def compare(args, binary, cpu, damping, record, name):
    """One table: LAMMPS and the project on the column with dissipative constant ``damping`` (A, s)."""
    n, steps, dt = args.grains, args.steps, args.dt
    column = HertzColumn(1.5, n, args.epsilon, damping=damping / STEEL.time)
    bound = stable_dt(column, "verlet")
    if dt > bound:
        sys.exit(f"dt={dt} is above verlet's stable bound {bound:.4g} for this column")
    peer = LammpsColumn(n, args.epsilon, damping=damping)
    w0 = peer.initial_w()
    t_end = steps * dt
    times = np.linspace(t_end / 10, t_end, 10)

    lammps_times, cpu_use, lammps_v = [], [], None
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory(prefix="bench_lammps_") as workdir:
            _, v, loop = peer.run(dt, [t_end], workdir, binary)
            cpu_use += re.findall(r"([0-9.]+)% CPU use", Path(workdir, "log.lammps").read_text())
        lammps_times.append(loop)
        lammps_v = v[-1]

    project, walls = {}, {}
    # the window needs grains at rest ahead of the wave: there the static state without
    # LAMMPS's rounding (w0 = 0), which then shows in the agreement
    for label, window, start in (("project, whole column", False, w0), ("project, window", True, None)):
        options = {"dt": dt, "window": window, "w0": start}
        walls[label] = _common.timed(column, times, "verlet", options, args.repeats)
        project[label] = walls[label].result, walls[label].median

    grain_steps = n * steps
    lammps_ns = 1e9 * statistics.median(lammps_times) / grain_steps
    damped = f", damped: A={damping:.4g} s, tau={damping / STEEL.time:.4g}" if damping else ""
    print(
        f"## LAMMPS ({binary}) against the project: N={n}, {steps} steps of dt={dt:g} T "
        f"(verlet bound {bound:.4g}), epsilon={args.epsilon:g}{damped}, core {cpu}, "
        f"median of {args.repeats}\n"
    )
    print("| code | time (s) | grain-steps done | ns per N x steps | LAMMPS / it | max dv at end (V) |")
    print("|---|---:|---:|---:|---:|---:|")
    lammps_wall = statistics.median(lammps_times)
    style = "granular (viscoelastic)" if damping else "gran/hertz/history"
    print(f"| LAMMPS {style} | {lammps_wall:.3f} | {grain_steps} | {lammps_ns:.2f} | 1 | |")
    for label, (result, wall) in project.items():
        ns = 1e9 * wall / grain_steps
        dv = float(np.abs(result.v[-1] - lammps_v).max())
        done = result.work["grain_steps"]
        print(f"| {label} | {wall:.4f} | {done} | {ns:.3f} | {lammps_ns / ns:.1f} | {dv:.2e} |")
        record.time(f"{name}/{label}/wall", walls[label])
        record.value(f"{name}/{label}/max_dv_at_end", dv, "V")
    record.time(f"{name}/LAMMPS/loop_time", lammps_times)
    print(f"\nLAMMPS's own '% CPU use' of its runs: {', '.join(cpu_use)} (below 100: the core was shared)")


if __name__ == "__main__":
    main()
