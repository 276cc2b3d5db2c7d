"""Every method on the paper's decay task: wall time, error and work, as a markdown table.

The task: alpha = 2, N = 10^4, the fields every 10 time units from t = 10 until the front
reaches depth 9000 (theory.front_arrival_time(9000, 2)). Each method runs with its defaults
(active window on) except where the table says otherwise. Error: max over outputs and grains
of |w - w_ref| / max |w_ref|, the reference being chebyshev with tol = 1e-13. Wall time: the
median of three runs after a warm-up run (which compiles the kernels), or one run when the
first takes more than 5 s. Pinned to one core.

    python -m benchmarks.bench_solvers [--quick]   # --quick: t up to 200, for a smoke test
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import numpy as np

from granular_column import Column, simulate, stable_dt
from granular_column.models import theory
from granular_column.solvers.steppers import STEPPER_VARIANTS


def cases(column):
    yield "chebyshev", {"tol": 1e-12}
    yield "modal", {}
    yield "dop853", {"rtol": 1e-8}
    for method, options in STEPPER_VARIANTS:
        dt = 0.9 * stable_dt(column, method, **options)
        yield method, {**options, "dt": dt}
        yield method, {**options, "dt": dt / 4}
    yield "verlet", {"dt": 0.9 * stable_dt(column, "verlet"), "window": False}  # kernel speed


def describe(options):
    parts = []
    for key, value in options.items():
        parts.append(f"{key}={value:.4g}" if isinstance(value, float) else f"{key}={value}")
    return ", ".join(parts)


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--quick", action="store_true", help="stop at t = 200 (a smoke test)")
    args = parser.parse_args()
    record = _common.start("solvers", args)

    alpha, n_grains = 2.0, 10_000
    t_end = 200.0 if args.quick else float(theory.front_arrival_time(9000, alpha))
    times = np.arange(10.0, t_end + 1e-9, 10.0)
    column = Column(alpha, n_grains)
    reference = simulate(column, times, "chebyshev", tol=1e-13)
    scale = np.abs(reference.w).max()
    print(
        f"alpha={alpha}, N={n_grains}, {len(times)} outputs t = {times[0]:g} .. {times[-1]:g}; "
        f"omega_max = {column.omega_max:.4f}; reference: chebyshev tol=1e-13\n"
    )
    print("| method | options | wall (s) | runs | error | work | grain-steps | ns/grain-step |")
    print("|---|---|---:|---:|---:|---|---:|---:|")
    walls = {}
    for method, options in cases(column):
        timing = _common.timed(column, times, method, options, single_run_above_s=5.0)
        result, wall = timing.result, timing.median
        error = np.abs(result.w - reference.w).max() / scale
        grain_steps = result.work.get("grain_steps")
        work = ", ".join(f"{k}={v}" for k, v in result.work.items() if not k.startswith("grain_") and v)
        per_step = f"{wall / grain_steps * 1e9:.3f}" if grain_steps else "-"
        print(
            f"| {method} | {describe(options)} | {wall:.3f} | {timing.runs} | {error:.2e} | {work} | "
            f"{f'{grain_steps:.3e}' if grain_steps else '-'} | {per_step} |",
            flush=True,
        )
        key = f"{method} {describe({k: v for k, v in options.items() if k != 'dt'})}".strip()
        if "dt" in options:
            key += f" dt={options['dt'] / stable_dt(column, method, **options):.3g} bound"
        record.time(f"{key}/wall", timing)
        record.value(f"{key}/error", error)
        if grain_steps:
            record.value(f"{key}/grain_steps", grain_steps)
            record.time(f"{key}/ns_per_grain_step", np.array(timing.walls) / grain_steps * 1e9, "ns")
        walls.setdefault(method, wall)
    print(f"\ndop853 / chebyshev wall-time ratio: {walls['dop853'] / walls['chebyshev']:.1f}")
    # the kernel alone: the full column, one output (no per-output copies and checks)
    dt = 0.9 * stable_dt(column, "verlet")
    timing = _common.timed(column, times[-1:], "verlet", {"dt": dt, "window": False})
    grain_steps = n_grains * int(np.ceil(times[-1] / dt * (1 - 1e-12)))
    kernel = np.array(timing.walls) / grain_steps * 1e9
    record.time("verlet kernel, full column, one output/ns_per_grain_step", kernel, "ns")
    print(f"verlet kernel, full column, one output at t={times[-1]:g}: {np.median(kernel):.3f} ns/grain-step")
    _common.finish(record, args)


if __name__ == "__main__":
    main()
