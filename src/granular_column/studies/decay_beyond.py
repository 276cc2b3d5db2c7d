"""Table I's decay law for one epsilon of the deep nonlinear scene, followed deeper than the scene.

Where the 1 % decay law never holds in the scene's column (its cells of
results/nonlinear_deep/impact_speeds.md read "> ... (off by ...)"), does it begin to hold
further down? One Hertz run at the deep scene's settings (config.yaml's nonlinear_deep, that
epsilon's own options; without its step check, whose tolerance is far below the percent
errors measured here) and the exact linear run of the same column (chebyshev, the deep
scene's options), to 0.899 N: the decay law's error |(v(z)/v(z/2)) / (v_lin(z)/v_lin(z/2)) - 1|
and v_max / v_lin at depths 10^3 2^k and at the deepest peak (the largest error within
+-10 % of each depth), and the depths below which the law holds within 1 % and 10 %.

    python -m granular_column.studies.decay_beyond --epsilon 14.7964 --n-grains 4000000 [--cpu 1]

docs/nonlinear.md quotes its answers.
"""

import argparse
import os
import time
from pathlib import Path

import numpy as np

from granular_column.measure import validity
from granular_column.models.column import Column
from granular_column.models.hertz import HertzColumn
from granular_column.scenes import nonlinear
from granular_column.scenes.deep import track_peaks
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear_deep import deep_scene, run_options

STOP_FRACTION = 0.899  # of N: the last output before the front reaches the column's end


def decay_beyond(config: dict, epsilon: float, n_grains: int):
    """The Hertz run and the linear run of the deep scene's column with ``n_grains``, kicked at
    ``epsilon``: (their comparison, :func:`granular_column.measure.validity.compare_with_linear`;
    a dict of what the runs were and how long they took)."""
    scene = {**deep_scene(config), "n_grains": n_grains}
    alpha, stop = scene["alpha"], STOP_FRACTION * n_grains
    times = interval_times(scene["interval"], stop, alpha)
    start = time.perf_counter()
    linear = track_peaks(Column(alpha, n_grains), times, method_options=config["deep"]["options"]).track
    linear_s = time.perf_counter() - start
    options = run_options(scene, epsilon)
    column = HertzColumn(alpha, n_grains, epsilon)
    start = time.perf_counter()
    track, _ = nonlinear.measure_peaks(
        column, times, scene["method"], stop_depth=stop, dt=nonlinear.scene_step(scene, epsilon), **options
    )
    info = {
        "method": scene["method"],
        "options": options,
        "hertz_s": time.perf_counter() - start,
        "linear_s": linear_s,
        "window_max": track.attrs["window_max"],
        "self_check": track.attrs["self_check"],
    }
    return validity.compare_with_linear(track, linear), info


def report(compared, info: dict, epsilon: float, n_grains: int) -> str:
    """The comparison as markdown: the decay law's error and v_max / v_lin at depths 10^3 2^k
    and at the deepest peak, and the depths below which the law holds within 1 % and 10 %."""
    lines = [
        f"epsilon={epsilon:g}, N={n_grains}, {info['method']} {info['options']}: the Hertz run "
        f"{info['hertz_s']:.0f} s (window up to {info['window_max']} grains, self-check "
        f"{info['self_check']:.2g}), the linear run {info['linear_s']:.0f} s; deepest peak "
        f"{compared['z_v'].max():.0f}\n",
        "| depth | decay law's error (largest within ±10 %) | v_max / v_lin |",
        "|---:|---:|---:|",
    ]
    inside = compared.dropna(subset=["ratio"])  # within the linear track
    z, error, ratio = (inside[key].to_numpy() for key in ("z_v", "decay_error", "ratio"))
    for depth in [*(1e3 * 2.0 ** np.arange(int(np.log2(z.max() / 1.1e3)) + 1)), z.max()]:
        near = np.abs(z / depth - 1) <= 0.1  # at the deepest: the last 10 %
        lines.append(f"| {depth:.3g} | {error[near].max():.4f} | {ratio[np.argmin(np.abs(z - depth))]:.4f} |")
    row = validity.validity_table([(epsilon, compared, 0)], (0.01, 0.1)).iloc[0]
    lines.append(
        f"\nwithin 1 % below depth {row['decay_depth_0.01']:.0f}, within 10 % below depth "
        f"{row['decay_depth_0.1']:.0f} (checked from depth 100); over the deepest decade off by up to "
        f"{100 * row['decay_error_tail']:.2f} %"
    )
    return "\n".join(lines)


def main(argv=None):
    import yaml

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epsilon", type=float, required=True)
    parser.add_argument("--n-grains", type=int, default=4_000_000)
    parser.add_argument("--config", default="config.yaml")
    parser.add_argument("--cpu", type=int, default=None, help="pin to this core")
    args = parser.parse_args(argv)
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})
    config = yaml.safe_load(Path(args.config).read_text())
    compared, info = decay_beyond(config, args.epsilon, args.n_grains)
    print(report(compared, info, args.epsilon, args.n_grains))


if __name__ == "__main__":
    main()
