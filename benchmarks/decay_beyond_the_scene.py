"""Table I's decay law for one epsilon of the deep nonlinear scene, followed deeper than the scene.

Where the 1 % decay law never holds in the 10^6-grain column (its cells of
results/nonlinear_deep/impact_speeds.md read "> 898854 (off by ...)"), does it begin to hold
further down? One Hertz run at the deep scene's settings (config.yaml's nonlinear_deep, that
epsilon's own options; without its step check, whose 1e-4 is far below the percent errors
measured here) and the exact linear run of the same column (chebyshev, the deep scene's
options), to 0.899 N; prints the decay law's error |(v(z)/v(z/2)) / (v_lin(z)/v_lin(z/2)) - 1|
and v_max / v_lin at depths 10^3 2^k and at the deepest peak (the largest error within
+-10 % of each depth), and the depths below which the law holds within 1 % and 10 %.

    python benchmarks/decay_beyond_the_scene.py --epsilon 14.7964 --n-grains 4000000 [--cpu 1]
"""

import os

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from granular_column import Column, HertzColumn  # noqa: E402
from granular_column.measure import validity  # noqa: E402
from granular_column.scenes import nonlinear  # noqa: E402
from granular_column.scenes.deep import track_peaks  # noqa: E402
from granular_column.scenes.grid import interval_times  # noqa: E402
from granular_column.scenes.nonlinear_deep import deep_scene, run_options  # noqa: E402

CONFIG = Path(__file__).resolve().parents[1] / "config.yaml"


def main(epsilon, n_grains):
    config = yaml.safe_load(CONFIG.read_text())
    scene = {**deep_scene(config), "n_grains": n_grains}
    alpha, stop = scene["alpha"], 0.899 * n_grains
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
    hertz_s = time.perf_counter() - start
    compared = validity.compare_with_linear(track, linear)
    print(
        f"epsilon={epsilon:g}, N={n_grains}, {scene['method']} {options}: the Hertz run "
        f"{hertz_s:.0f} s (window up to {track.attrs['window_max']} grains, self-check "
        f"{track.attrs['self_check']:.2g}), the linear run {linear_s:.0f} s; deepest peak "
        f"{compared['z_v'].max():.0f}\n"
    )
    print("| depth | decay law's error (largest within ±10 %) | v_max / v_lin |")
    print("|---:|---:|---:|")
    inside = compared.dropna(subset=["ratio"])  # within the linear track
    z, error, ratio = (inside[key].to_numpy() for key in ("z_v", "decay_error", "ratio"))
    for depth in [*(1e3 * 2.0 ** np.arange(int(np.log2(z.max() / 1.1e3)) + 1)), z.max()]:
        near = np.abs(z / depth - 1) <= 0.1  # at the deepest: the last 10 %
        print(f"| {depth:.3g} | {error[near].max():.4f} | {ratio[np.argmin(np.abs(z - depth))]:.4f} |")
    row = validity.validity_table([(epsilon, compared, 0)], (0.01, 0.1)).iloc[0]
    print(
        f"\nwithin 1 % below depth {row['decay_depth_0.01']:.0f}, within 10 % below depth "
        f"{row['decay_depth_0.1']:.0f} (checked from depth 100); over the deepest decade off by up to "
        f"{100 * row['decay_error_tail']:.2f} %"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epsilon", type=float, required=True)
    parser.add_argument("--n-grains", type=int, default=4_000_000)
    parser.add_argument("--cpu", type=int, default=None, help="pin to this core")
    args = parser.parse_args()
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})
    main(args.epsilon, args.n_grains)
