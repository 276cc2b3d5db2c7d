# Configuration of the paper pipeline. Every block is one scene: it models only the
# grains, the times and the accuracy that its figures need. Validated against
# workflow/schemas/config.schema.yaml and granular_column.scenes.config.check_config.
#
# The method of every scene is chebyshev, the fastest method at Table I's accuracy on the
# work-precision chart (results/figures/work_precision.png, README "Which method for which
# job"): 1.2-1.4x faster than rkn4, the best stepper, 7-8x faster than the paper's gear5 and
# 25-29x faster than dop853. It is exact to its tol, its cost hardly depends on tol, and it
# has no step to fit to every alpha of a scene.

# Where every output goes (CI writes a second run elsewhere and compares).
results_dir: results

# Figs 1-2: the paper's column, N = 10^3, snapshots at the paper's times. With Eq. (3)
# the front reaches the bottom at t ~ 237, so t = 250 and 350 include the reflection;
# the figures and captions say so, the times stay as the paper gives them.
profiles:
  alpha: 2.0
  n_grains: 1000
  times: [50, 150, 250, 350]
  method: chebyshev  # exact; the four snapshots cost 4 ms
  options: {}  # the defaults: tol = 1e-12 per output interval

# Figs 3-6 and Table I: N = 10^4, the peaks every `interval` until the front reaches
# `stop_depth`, at every alpha of the grid (it includes Table I's 1.5, 2, 3, 4, 5).
decay:
  alpha: [1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0]
  n_grains: 10000
  interval: 10
  stop_depth: 9000
  method: chebyshev  # exact to `tol` per interval, with the active window
  options: {}  # the defaults: tol = 1e-12 per output interval
  figure_alpha: 2.0  # the alpha of Figs 3-4
  fit:
    # The local exponent uses two maxima `lag` apart and is fitted for z >= z_min.
    # The first lag and first z_min give the value; the others give the error bar.
    lags: [10, 20]
    z_min: [1000, 500, 2000]

# Fig 7: snapshots when the front z0(t) is at each depth, rescaled by Section IV.
collapse:
  alpha: [1.5, 3.0, 5.0]
  n_grains: 10000
  depths: [1000, 2000, 3000, 4000, 5000, 6000, 7000, 8000, 9000]
  method: chebyshev
  options: {}  # the defaults: tol = 1e-12 per output interval
  x_range: [-12, 4]  # the part of the rescaled pulse that is kept and plotted

# Fig 8 and the deep extrapolation (snakemake all, not snakemake paper): does the decay reach
# the long-wave theory? N = 10^6, peaks every `interval` until the front reaches
# `stop_depth`, tracked while simulating (granular_column.scenes.deep, the moving window): no
# fields are stored. One job per alpha. The check in scenes.config.check_config keeps the
# front plus `ahead` pulse lengths inside the column.
deep:
  alpha: [1.5, 2.0, 2.5, 3.0, 4.0, 5.0]
  n_grains: 1000000
  interval: 10
  stop_depth: 900000
  ahead: 10  # pulse lengths L(z0) ahead of the front that must stay inside the column
  options: {window: moving}  # chebyshev's options (tol: 1e-12 by default)
  fit:
    lag: 10  # the local exponent from two maxima `lag` apart, as in Figs 3-4
    # beta_eff(z) = beta_inf + c z^-p: p free (within p_bounds), the paper's 1/3, the
    # uniform chain's 2/3; each fitted for z >= each z_min. beta_inf is the midpoint of the
    # range over every (model, z_min), its uncertainty the half-width.
    models: [free, 0.3333333333333333, 0.6666666666666666]
    p_bounds: [0.05, 2.0]
    z_min: [1000, 10000, 100000]
  figure:
    z_range: [100, 1000000]  # the depths plotted in Fig 8

# Table I of the paper, to compare with.
table:
  paper:
    - {alpha: 1.5, beta1: 0.101, beta2: 0.268}
    - {alpha: 2.0, beta1: 0.136, beta2: 0.219}
    - {alpha: 3.0, beta1: 0.167, beta2: 0.189}
    - {alpha: 4.0, beta1: 0.187, beta2: 0.194}
    - {alpha: 5.0, beta1: 0.200, beta2: 0.202}

# Studies beyond the paper: part of `snakemake all`, not of `snakemake paper`. Their
# outputs hold wall times, so they differ from run to run. See docs/methods.md.
studies:
  # Speed against accuracy on the decay scene's task (its n_grains, times and fit above),
  # at each alpha. Each method is swept over its accuracy setting; the error is measured
  # against `reference`. Costs about 2 minutes on 2 cores (62 s + 59 s, measured).
  work_precision:
    alpha: [2.0, 5.0]
    reference: {method: chebyshev, options: {tol: 1.0e-13}}
    beta_target: 5.0e-4  # Table I's three digits: |error of beta| below half the last digit
    sweep:
      repeats: 3  # wall time: the median of 3 runs after a JIT warm-up...
      single_run_above_s: 5.0  # ...or of one run, if it takes longer than this
      probe: 1.05  # a fixed-step method first runs at probe * stable_dt (expected to fail),
      start: 0.95  # then at start * stable_dt and smaller steps,
      ratio: 0.5  # each `ratio` times the last, at most max_points of them,
      max_points: 12
      target_error: 1.0e-8  # until the field error is below this,
      max_run_matvecs: 3.0e+9  # or the next run would do more grain matvecs than this.
      # The others run at each of their values until the field error is below target_error.
      # No stop depends on a wall time: a rerun makes the same points (work_precision.csv),
      # only their times move (work_precision_timing.csv).
    methods:
      - {method: verlet}
      - {method: rkn4}
      - {method: rk4}
      - {method: gear5, options: {corrector: "3/16"}}
      - {method: gear5, options: {corrector: "3/20"}}
      - {method: chebyshev, setting: tol, values: [1.0e-2, 1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]}
      # with its default omega_cut = 6 the modal method keeps every mode the kick excites
      # whatever tol is, so its first point is already at its accuracy floor (~1e-10)
      - {method: modal, setting: tol, values: [1.0e-2, 1.0e-6, 1.0e-10]}
      - {method: dop853, setting: rtol, values: [1.0e-3, 1.0e-6, 1.0e-9], linked: {atol: 1.0e-3}}
  # The largest stable dt of each explicit method, by bisection on actual runs: from a random
  # state filtered towards the fast modes (the paper's kick leaves them at rest), a run is
  # stable if its energy stays below `energy_growth` times the initial energy for `periods`
  # periods of omega_max. About a minute on 2 cores.
  stability:
    alpha: [1.5, 3.0, 5.0]
    n_grains: [100, 1000, 10000, 100000]
    test:
      periods: 200
      energy_growth: 10.0
      checks: 20  # energy checks per run
      rel_tol: 0.005  # bisection stops when the bracket is this narrow (relative)
      seed: 0
      power: 4  # the state is (A / omega_max^2)^power times a Gaussian random vector
    # The same test for runs of different lengths, on one column: weak instabilities show
    # only in long runs. The decay scene's runs last 4000-5000 periods of omega_max.
    run_length:
      alpha: 5.0
      n_grains: 1000
      periods: [10, 30, 100, 300, 1000, 3000, 10000, 30000]
    methods:
      - {method: verlet}
      - {method: rkn4}
      - {method: rk4}
      - {method: gear5, options: {corrector: "3/16"}}
      - {method: gear5, options: {corrector: "3/20"}}

# Beyond the paper (issue 10): the nonlinear Hertz column under gravity (granular_column.models.hertz)
# kicked at strength epsilon = V T / Delta_1, against the exact linear run of the same column.
# Part of `snakemake all`, not of `snakemake paper`. Figs 9-10, results/nonlinear/.
nonlinear:
  alpha: 1.5  # Hertz spheres
  n_grains: 10000
  # half decades from 1e-3 to 1e4; 1e3 is a 0.66 m/s impact of 10 mm steel beads (beads below)
  epsilon: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0]
  interval: 10  # the peaks every 10 time units...
  stop_depth: 9000  # ...until the velocity peak passes this depth (or the linear front does)
  samples: 10  # overlaps sampled per interval, for the contacts that open
  # Sensors (issue 15): the force beyond the static load and the velocity that an experiment
  # records at these grains (measure/sensors.py), sampled in the scene's own run until the
  # pulse has passed the deepest (the steppers' dense output: the samples do not move the
  # steps, docs/solvers.md). sensor_interval 0.02 resolves every maximum
  # to 3e-5 relative with the parabola through three samples (eps = 1e4, where the pulse
  # passes a grain in 0.3 time units; 4e-7 at eps <= 100; 1e-3 at 0.05).
  sensors: [10, 100, 1000]
  sensor_interval: 0.02
  figure_sensors: [0.01, 30.0, 300.0]  # Fig 11's epsilons: the linear limit, 1.6 and 2.6 times its force at n = 10
  # The method, from the work-precision chart of the nonlinear scene
  # (results/figures/work_precision_nonlinear.png, results/nonlinear/work_precision.csv):
  # rkn4 near its bound is the quickest run at the accuracy Fig 10 needs (peak velocity to
  # 1e-3, ten times below its 1 % contour), at eps = 1 and 100 alike: at 0.95 x stable_dt
  # it takes 0.018-0.027 s with a peak error of 8e-6 (eps = 1) and 2e-4 (eps = 100). verlet
  # needs 1/16 of its bound for 1e-3 (0.07-0.18 s, 4-7x slower); gear5 3/16 at its bound
  # takes 0.05-0.08 s (3x slower, far more accurate than needed); dop853 0.2-0.3 s (11-12x)
  # and misses 1e-3 at eps = 100 with rtol = 1e-4. No exact method takes a HertzColumn.
  # The step is set by stability, not accuracy. (Medians of 3 runs on a shared machine: the
  # wall times still vary by up to 1.5x from run to run.)
  method: rkn4
  dt_fraction: 0.9  # dt = dt_fraction * stable_dt(HertzColumn(alpha, n_grains, epsilon), method)
  # ...and shorter while the pulse is short (solvers/step_control.py): each output interval at
  # most the pulse's passage time over pulse_steps. At 0.9 x stable_dt alone the peak track of
  # eps >= 1000 is off by up to 1e-1 (eps = 1e4, N = 3000, to depth 2000, against dt/10);
  # pulse_steps 8, 12, 16 bring that to 2e-4, 3e-5, 9e-7 (eps = 1e5, 12: 6e-5; eps <= 100, 12:
  # 1e-5). Every run checks it: peak_tol. 20, not 16: at 16 the run at eps = 3e4 (the deep
  # scene's opening contacts) moved v_max by 1.2e-4 at dt/2, at 20 by 3.0e-5 (1e4: 2.8e-5).
  options: {pulse_steps: 20}
  peak_tol: 1.0e-4  # each run's peak track's step error stays below (Richardson at 1.11 dt; dt/2 decides above it) or StepTooCoarseError
  linear: {method: chebyshev, options: {}}  # the linear prediction: exact, tol 1e-12
  tolerances: [0.01, 0.1]  # the contours of Fig 10: linear peak velocity within 1 % and 10 %
  axis_material: steel  # the beads of Fig 10's speed axis and of nonlinear_deep.speed_runs (in `materials`)
  speeds: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 0.1, 0.3, 1.0, 3.0]  # m/s, the README table
  # Contact losses (issue 16): the column of each material's beads with viscoelastic contacts
  # (the `materials` and `restitution` blocks below; models.beads.material_units gives its
  # epsilon for an impact speed and its damping tau = A / T), kicked at those of the scene's epsilons that cover
  # `speeds`, beside its conservative twin at the same outputs (granular_column.scenes.losses),
  # until the losses change the peak velocity by more than `tolerance`: the loss depth of
  # impact_speeds.md and Fig 10.
  losses:
    materials: [steel, brass, glass, ptfe]
    tolerance: 0.1  # the loss depth: beyond it, the peak velocity changes by more than this
    # the README's answer as a function of e: the axis material's loss depths for each of these
    # restitutions at `speed` (m/s), at every impact speed of `speeds` (its own epsilon)
    restitution_sweep: {values: [0.8, 0.9, 0.95, 0.98, 0.99], speed: 1.0}
    # A run stops once the change exceeds stop_change, so that the loss depth, the last
    # crossing of `tolerance` (measure.losses.loss_depth), is crossed for good: near the top
    # the peak read from three grains wiggles by about 0.005.
    stop_change: 0.15
    # Outputs of the damped run and its twin: every `interval`, from interval / growth on
    # every `growth` times the time. The losses take over a few grains from the top, and a
    # pulse a few grains wide is compared at the same depth only if both runs are sampled well
    # within a grain (at epsilon = 1e4 it moves 4.5 grains per time unit); deeper down it is
    # broader. With 0.02 the loss depths agree with 0.01's to 0.1 % (0.05 is 5 % off at glass,
    # eps = 1000; 0.1, 17 % at brass, eps = 3).
    interval: 0.02
    growth: 0.002
    method: rk4
    # Half the stable step: at 0.9 x stable_dt glass's loss depth at eps = 1 is off by 1.6 %
    # (357.5 against 352.0 at dt/16; its step check refused it), at 0.45 by 8e-5
    # (python -m tools.loss_step_accuracy glass 1). The steps once landed on the outputs
    # every 0.02, which hid it; the steppers now keep their own grid (solvers.dense).
    dt_fraction: 0.45
    # ...and shorter while the pulse is short (pulse_steps, as the loss map's columns). The
    # steps no longer land on the outputs (solvers.dense), so the step is this one: at 0.9 x
    # stable_dt alone steel's loss depth is off by 1.0 % at eps = 100 and 5.3 % at 1e4, with
    # pulse_steps 12 by 1.4e-5 and 5.6e-5, at half of it by 1.2e-6 and 1.6e-5 (against dt/16:
    # python -m tools.loss_step_accuracy steel 100 10000 1; docs/losses.md). Every run checks it:
    options: {pulse_steps: 12}
    step_tol: 0.01  # each material run's loss depth, rerun at dt/2 and 2 x pulse_steps, moves by less (or StepTooCoarseError)
  # The loss map (issue 29; granular_column.scenes.loss_map): in the paper's units every bead
  # at every speed is a point (epsilon, tau), so one grid of damped runs answers for all of
  # them (the `bead` target, granular-column bead). Each cell as the runs above (the `losses`
  # settings), its twin shared by every tau of one epsilon and column; each tau in the first
  # (smallest) column whose min_tau it reaches. tau = 1e-4 is left out: its 10 % loss depth
  # lies near 5e5 at small epsilon, and a 10^6-grain cell there took 53 s (17 epsilons:
  # about 9 core-minutes, over the map's 5-minute budget; docs/losses.md).
  loss_map:
    epsilon: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0, 3.0e+4, 1.0e+5]
    tau: [3.0e-4, 1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 0.1]
    tolerances: [0.01, 0.1]  # the loss depths: the peak velocity changed by more than these
    step_tol: 0.02  # every cell rerun at half the step: its loss depths move by less (or StepTooCoarseError)
    # pulse_steps: the step control shortens the step while the pulse is short (solvers/
    # step_control.py); without it the 10 % depth at eps = 300, tau = 3e-4 moved by 8 % at
    # dt/2 (633 against 585), with 12 by 3e-5
    columns:
      - {min_tau: 1.0e-3, n_grains: 10000, stop_depth: 9000, options: {pulse_steps: 12}}
      - {min_tau: 3.0e-4, n_grains: 100000, stop_depth: 90000, options: {window: moving, pulse_steps: 12}}
  # Speed against accuracy at two kick strengths, on a shorter task (the same column, the
  # peaks until depth `stop_depth`). The reference (granular_column.studies.nonlinear_precision)
  # is rkn4 at `reference_fraction` of its bound and at half that step, extrapolated to dt = 0
  # (Richardson, order 4; its error, from 2 dt and dt: 1e-13); where that error exceeds
  # target_error / 100 (eps = 100: a contact opens, the force is not smooth), dop853 at
  # `reference_rtol` (atol 1e-3 rtol; just above scipy's floor, 100 x machine epsilon).
  work_precision:
    epsilon: [1.0, 100.0]
    stop_depth: 2000
    reference_fraction: 0.02
    reference_rtol: 2.5e-14
    sweep:
      repeats: 3  # wall time: the median of 3 runs after a warm-up on the same column...
      single_run_above_s: 1.0  # ...or one run, if it takes longer than this
      probe: 0  # the steppers refuse a step above their bound for a HertzColumn
      start: 0.95
      ratio: 0.5
      max_points: 12
      target_error: 1.0e-10
      max_run_matvecs: 2.5e+9  # (as studies.work_precision.sweep: no stop on a wall time)
    methods:
      - {method: verlet}
      - {method: rkn4}
      - {method: gear5, options: {corrector: "3/16"}}
      - {method: dop853, setting: rtol, values: [1.0e-4, 1.0e-7, 1.0e-10], linked: {atol: 1.0e-3}}
# The nonlinear scene followed to 10^6 grains (issue 15; granular_column.scenes.nonlinear_deep):
# the `nonlinear` scene's alpha, output interval, method, step (dt_fraction, pulse_steps), its
# per-run step check (peak_tol) and contours, in the deep scene's column (its alpha = 1.5 run
# is the linear prediction), under the steppers' moving window, until the velocity peak passes
# stop_depth. Its cut follows the wake the run measures behind the pulse (solvers.step_cone),
# which at eps >= 1e3 the solitary wave outruns: windows of 1300-3500 grains at every epsilon
# (the energy's bound alone took 27 442 at 5000). Run times: docs/nonlinear.md.
nonlinear_deep:
  n_grains: 1000000
  # The half decades from 1e-3 to 1e5, and between 100 and 5000 more points for the crossover
  # fits n*(eps) (8 or more above the 10 % criterion's floor, depth 100)
  epsilon: [1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 200.0, 300.0, 500.0, 700.0, 1000.0, 1500.0, 2000.0, 3000.0, 5000.0, 1.0e+4, 3.0e+4, 1.0e+5]
  stop_depth: 899000  # every peak within the linear run's track (deep.stop_depth)
  # impact speeds (m/s) of the axis material's beads run at their own epsilon: their cells of
  # impact_speeds.md read these runs. Between the grid's eps = 3 and 100 the depth of the 1 %
  # decay law is not monotone in eps (depth 100 at 3, beyond the column at 10 and 30, 959 at
  # 100), so interpolating between grid points cannot answer there.
  speed_runs: [3.0e-3, 1.0e-2, 3.0e-2]
  # sensors recorded while the pulse passes them, in the run that measures the peaks
  # (measure.passages: the records placed from the run's own peak track)
  sensors: [10, 100, 1000, 10000, 100000]
  # the moving window; its step follows the window's own frequency bound (window_step: shallow
  # contacts are softer; 17 % fewer steps at 10^6 grains, every run still step-checked);
  # 16 steps per solitary wave, not the 10^4 scene's 20: its runs meet peak_tol at 16 (1e4:
  # 1.1e-5, 3e4: 2.2e-5 at dt/2); 128 while the pulse forms in the top grains, where contacts
  # open (solvers.step_control.forming: at eps = 1e5, N = 2e4, the track's error at 32 falls
  # from 2.5e-5 to 1.3e-6 with it; python -m benchmarks.bench_pulse_steps --tables forming)
  # control_every 10: the step control's decision once per output interval, as when it decided
  # from the outputs (every 1 cost 2.3 s of a 8.9 s run at 10^5 grains: docs/solvers.md)
  options: {window: moving, window_step: true, pulse_steps: 16, forming_steps: 128, control_every: 10}
  # single runs' options over those. eps = 30: at t = 4.3e4 (depth 2.9e5) its velocity peak
  # jumps back 170 grains to a lobe behind that has grown as high (the lag ratio goes from
  # 0.51 to 2.30 pulse lengths and stays), and at lag_safety 1.5 the cone check refuses the
  # window at depth 6.7e5 (2: at 8.1e5); 3 passes, its cuts at least 69 grains behind the
  # measured span (2.5 with speed_safety 3: 27). Rerun one with these options changed:
  # python -m benchmarks.bench_hertz --tables deep-run --epsilon 30 --cpu 1
  # eps = 1e5: its solitary wave is 2 grains wide; at 16 steps per passage the step check
  # moves v_max by 1.2e-4 (at t = 6.8e4), at 24 by 2.2e-5 (--tables deep-run --epsilon 1e5)
  # step_route doubling: the step check at dt / 2 alone, where the coarse route never decided
  # (every regeneration since it came: at 1e-3 its order check reads p_obs = 0, at the others
  # its estimate is above peak_tol), so that the run pays for one check, not both
  # (solvers.step_check; docs/solvers.md "Step check")
  epsilon_options:
    - {epsilon: 1.0e-3, step_route: doubling}
    - {epsilon: 10.0, step_route: doubling}
    - {epsilon: 30.0, options: {lag_safety: 3.0}}
    - {epsilon: 5000.0, step_route: doubling}
    - {epsilon: 3.0e+4, step_route: doubling}
    - {epsilon: 1.0e+5, options: {pulse_steps: 24}, step_route: doubling}
    - {speed: 3.0e-2, options: {lag_safety: 3.0}}  # eps = 44.4: as eps = 30 (1.5 fails at t = 9.5e4)
# Bead materials: what handbooks give reliably, E (Pa), nu and rho (kg/m^3), each with its
# source, and the diameter (m; the project's 10 mm for all, a choice, not a material
# constant). From them follow K, Delta_1, T and epsilon = V T / Delta_1 (models.beads).
materials:
  steel:
    youngs_modulus: 2.0e+11
    poisson_ratio: 0.3
    density: 7800.0
    diameter: 0.01
    sources:
      youngs_modulus: "Gere, Mechanics of Materials (5th ed.): steel 190-210 GPa"
      poisson_ratio: "Gere, Mechanics of Materials (5th ed.): steel 0.27-0.30"
      density: "Gere, Mechanics of Materials (5th ed.): steel 7850 kg/m^3"
  brass:
    youngs_modulus: 1.01e+11
    poisson_ratio: 0.35
    density: 8500.0
    diameter: 0.01
    sources:
      youngs_modulus: "Dowling, Mechanical Behavior of Materials, Table 5.2: brass 70Cu-30Zn"
      poisson_ratio: "Dowling, Mechanical Behavior of Materials, Table 5.2: brass 70Cu-30Zn"
      density: "Gere, Mechanics of Materials (5th ed.): brass 8400-8600 kg/m^3"
  glass:
    youngs_modulus: 6.9e+10
    poisson_ratio: 0.2
    density: 2500.0
    diameter: 0.01
    sources:
      youngs_modulus: "Dowling, Table 5.2, and Callister, App. B: soda-lime glass 69 GPa"
      poisson_ratio: "Dowling, Mechanical Behavior of Materials, Table 5.2: soda-lime glass"
      density: "Gere, Mechanics of Materials (5th ed.): glass 2400-2800 kg/m^3"
  ptfe:
    youngs_modulus: 5.0e+8
    poisson_ratio: 0.46
    density: 2170.0
    diameter: 0.01
    sources:
      youngs_modulus: "Callister, App. B: PTFE 0.40-0.55 GPa (static; higher at impact rates)"
      poisson_ratio: "Callister, Materials Science and Engineering, App. B: PTFE"
      density: "Callister, Materials Science and Engineering, App. B: PTFE"

# The restitution of two beads of each material: the user's input, not a material constant.
# The coefficient e, the relative speed it was measured at (m/s), and its source: a citation
# of a measurement of that bead pair, or the word `assumed`. Viscoelastic (Kuwabara-Kono)
# contacts take their dissipative constant A, and tau = A / T, from it
# (models.beads.material_units). Every table and figure that uses an assumed e says so where
# the number is printed; the README answers as a function of e (results/nonlinear/restitution_sweep.md).
# None of these four is a measurement of 10 mm beads at 1 m/s: steel's 0.85 is a DEM
# calibration (Hlosta et al., Processes 8, 222 (2020)); glass's 0.97 is quoted by Sunday et
# al., MNRAS 498, 1062 (2020) from Foerster et al., Phys. Fluids 6, 1108 (1994) (other
# beads, the speed not given); brass and PTFE take steel's value, no e having been found.
restitution:
  steel: {value: 0.85, speed: 1.0, source: assumed}
  brass: {value: 0.85, speed: 1.0, source: assumed}
  glass: {value: 0.97, speed: 1.0, source: assumed}
  ptfe: {value: 0.85, speed: 1.0, source: assumed}
