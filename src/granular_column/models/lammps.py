"""The steel column of HertzColumn built in LAMMPS, the peer code of tests/test_lammps.py and
benchmarks/bench_lammps.py (``python -m benchmarks.bench_lammps``).

LAMMPS (Debian's ``lammps`` package, binary ``lmp``) runs N beads of one material in SI units,
``atom_style sphere``, on a vertical line (x = y = 0) above one more bead of the same material
that is never integrated (it stays where it is: the wall). The contact law is
``pair_style gran/hertz/history kn kt gamma_n gamma_t xmu dampflag``, whose normal force is

    F = kn sqrt(R_eff) delta^(3/2) - m_eff gamma_n sqrt(R_eff delta) v_n,   R_eff = R_i R_j / (R_i + R_j)

(src/GRANULAR/pair_gran_hertz_history.cpp: ccel = (kn delta / r - damp) sqrt(delta R_eff),
force ccel r; no force where delta <= 0). With gamma_n = gamma_t = kt = xmu = 0 only the Hertz
term is left, m_eff drops out, and F = K delta^(3/2) with the project's
K = E sqrt(2 R) / (3 (1 - nu^2)) (granular_column.models.beads.hertz_stiffness) for

    kn = K / sqrt(R_eff) = K / sqrt(R / 2) = 2 E / (3 (1 - nu^2)) = (4/3) E*,   E* = E / (2 (1 - nu^2))

(measured: tests/test_lammps.py, two beads at rest, to 1e-13). The wall bead has the same
R_eff, so the last contact has the same K, as in HertzColumn (a flat wall would give sqrt(2) K).
Gravity is ``fix gravity`` on the moving beads; the integrator is ``fix nve`` (velocity Verlet:
half kick, drift, force, half kick; the project's "verlet"). No torque arises (no tangential
force), so the rotational degrees of freedom stay at zero. The neighbour skin is half a bead
and the list is checked every step: no contact is missed.

Static state. Bead n (n = 1..N from the top) sits at z_n = z_wall + (N + 1 - n) 2R - sum_{k>=n}
delta_k with delta_k = Delta_1 k^(1/alpha), summed in exact rational arithmetic and rounded
once to float64. The column is centred on z = 0: for N = 200 every bead has |z| < 1 m, a
position resolution of 1.1e-16 m = 3.6e-9 Delta_1 (10 mm steel: Delta_1 = 31 nm); the largest
rounding is 1.8e-9 Delta_1, and the net force it leaves at rest is at most 4e-8 m g. The
rounding is handed to the project as its initial displacement w0, so both codes start from the
same state. (N = 10^4, a 100 m column: rounding 1.1e-7 Delta_1, net force 1.3e-5 m g.)

Conversion to the paper's units (granular_column.models.hertz): w_n = -(z_n - z_n^static) /
(V T) (w points down), w_n' = -v_z / V, t = t_SI / T, epsilon = V T / Delta_1.

Damped contacts (``damping`` A > 0: HertzColumn(..., damping=A / T)). gran/hertz/history's
damping is m_eff gamma_n sqrt(R_eff delta) v_n, not the project's; ``pair_style granular``
with ``hertz/material E eta_n0 nu damping viscoelastic`` is (src/GRANULAR/pair_granular.cpp)

    F = (4/3) E_eff sqrt(R_eff) delta^(3/2) + eta_n0 m_eff sqrt(R_eff delta) delta',

E_eff = 1 / ((1 - nu^2)/E + (1 - nu^2)/E) = E / (2 (1 - nu^2)), m_eff = m_i m_j / (m_i + m_j),
and ``limit_damping`` sets F = 0 where it would be attractive (the project's clamp). The first
term is K delta^(3/2) with the project's K; the project's damping term (3/2) A K delta^(1/2)
delta' = 2 A E_eff sqrt(R_eff delta) delta' is the second for eta_n0 = 2 A E_eff / m_eff
(:func:`granular_eta`). m_eff is m / 2 between two moving beads, and also on the wall bead's
contact: it is not integrated, but LAMMPS takes its mass m (no ``fix freeze``, which would
set m_eff = m). So the last contact has the same law as the others, as the project's wall
contact has (the same f_n, with v_{N+1} = 0): one eta_n0 for every contact. Measured
(tests/test_lammps.py): a damped collision of two beads and of a bead on the frozen bead
give the project's verlet rebound at the same step to rounding, and the restitution module's
e (0.85 and 0.8833 for steel at 1 m/s) to LAMMPS's step error.

Dashpot contacts (``eta`` > 0, kg/s: DashpotColumn(..., damping=gamma_for(eta, units)),
granular_column.models.dashpot). ``hertz/material E eta_n0 nu damping velocity`` has the
damping force -eta_n0 v_n (src/GRANULAR/pair_granular.cpp: damp_normal = 1 for ``velocity``,
Fdamp = -eta_n0 damp_normal vnnr), so F = K delta^(3/2) + eta_n0 delta', the project's law in
SI with eta_n0 = eta (:func:`dashpot_pair_lines`), on every contact: no mass enters, so the
wall bead's contact needs nothing of its own either. ``limit_damping`` is the clamp.
"""

import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property
from pathlib import Path

import numpy as np

from granular_column.models.beads import STEEL_10MM, bead_units

G = 9.81  # m/s^2, bead_units' default
LAMMPS_BINARIES = ("lmp", "lmp_serial", "lmp_mpi")  # Debian installs lmp


def lammps_binary() -> str | None:
    """Path of the LAMMPS executable, or None if none of LAMMPS_BINARIES is on PATH."""
    for name in LAMMPS_BINARIES:
        path = shutil.which(name)
        if path:
            return path
    return None


def granular_eta(damping, youngs_modulus, poisson_ratio, mass):
    """pair granular's eta_n0 (1/s) of ``damping viscoelastic`` for the project's dissipative
    constant A = ``damping`` (s), beads of one material and mass m (m_eff = m / 2)."""
    effective_modulus = youngs_modulus / (2 * (1 - poisson_ratio**2))
    return float(2 * damping * effective_modulus / (mass / 2))


def pair_lines(kn=None, damping=0.0, beads=STEEL_10MM, mass=None):
    """The pair_style and pair_coeff lines: gran/hertz/history with ``kn`` (elastic), or
    pair granular, Hertz with viscoelastic damping for A = ``damping`` (s) and limit_damping."""
    if not damping:
        return [f"pair_style gran/hertz/history {float(kn)!r} 0.0 0.0 0.0 0.0 0", "pair_coeff * *"]
    modulus, nu = beads["youngs_modulus"], beads["poisson_ratio"]
    eta = granular_eta(damping, modulus, nu, mass)
    return [
        "pair_style granular",
        f"pair_coeff * * hertz/material {float(modulus)!r} {eta!r} {float(nu)!r} damping viscoelastic "
        "tangential linear_nohistory 0 0 limit_damping",
    ]


def dashpot_pair_lines(eta, beads=STEEL_10MM):
    """The pair_style and pair_coeff lines of Hertz contacts with a dashpot ``eta`` (kg/s) on the
    normal relative velocity (``damping velocity``: eta_n0 = eta) and limit_damping."""
    modulus, nu = beads["youngs_modulus"], beads["poisson_ratio"]
    return [
        "pair_style granular",
        f"pair_coeff * * hertz/material {float(modulus)!r} {float(eta)!r} {float(nu)!r} damping velocity "
        "tangential linear_nohistory 0 0 limit_damping",
    ]


def gran_hertz_kn(stiffness, radius):
    """gran/hertz/history's kn for two beads of ``radius`` with F = stiffness delta^(3/2):
    K / sqrt(R_eff), R_eff formed as LAMMPS forms it (R_i R_j / (R_i + R_j))."""
    return float(stiffness / np.sqrt(radius * radius / (radius + radius)))


@dataclass(frozen=True)
class LammpsColumn:
    """``n_grains`` beads (``beads``: STEEL_10MM's keys) on a frozen bead, the top one kicked
    down at V = epsilon Delta_1 / T. ``stiffness_factor`` scales the kn given to LAMMPS only
    (the static positions stay those of the true K): a negative control. ``damping``: the
    dissipative constant A (s) of viscoelastic contacts (pair granular, see the module
    docstring); the project's column has damping A / T."""

    n_grains: int
    epsilon: float
    beads: tuple = tuple(STEEL_10MM.items())
    stiffness_factor: float = 1.0
    damping: float = 0.0
    eta: float = 0.0  # kg/s: a dashpot on every contact instead (dashpot_pair_lines)

    @cached_property
    def units(self):
        return bead_units(**dict(self.beads), g=G)

    @property
    def radius(self) -> float:
        return 0.5 * dict(self.beads)["diameter"]

    @property
    def speed(self) -> float:
        """The kick V, m/s."""
        return self.units.speed(self.epsilon)

    @property
    def kn(self) -> float:
        return gran_hertz_kn(self.units.stiffness * self.stiffness_factor, self.radius)

    @cached_property
    def _static(self):
        """(z of the N beads and the wall as float64, their rounding z_float - z_exact in m)."""
        n, contact = self.n_grains, Fraction(self.radius + self.radius)
        overlaps = self.units.overlap * np.arange(1, n + 1, dtype=float) ** (1 / self.units.alpha)
        exact = [Fraction(0)] * (n + 1)  # index n: the wall; index n-1 .. 0: grains N .. 1
        for k in range(n - 1, -1, -1):  # grain k+1 sits on contact k+1 (overlap delta_{k+1})
            exact[k] = exact[k + 1] + contact - Fraction(float(overlaps[k]))
        centre = (exact[0] + exact[-1]) / 2
        exact = [z - centre for z in exact]
        z = np.array([float(q) for q in exact])
        rounding = np.array([float(Fraction(zf) - q) for zf, q in zip(z, exact, strict=True)])
        return z, rounding

    @property
    def static_z(self) -> np.ndarray:
        """Centre heights, m: grains 1..N (top first), then the wall bead."""
        return self._static[0]

    def initial_w(self) -> np.ndarray:
        """The project's w0: the float64 rounding of the static heights, in units of V T."""
        return -self._static[1][:-1] / (self.speed * self.units.time)

    def data_file(self) -> str:
        """read_data input: the beads (top first, id 1) and the wall bead (id N + 1)."""
        d = dict(self.beads)["diameter"]
        z = self.static_z
        margin = 4 * d
        lines = [
            "granular column (granular_column.models.lammps)",
            "",
            f"{self.n_grains + 1} atoms",
            "1 atom types",
            "",
            f"{-margin} {margin} xlo xhi",
            f"{-margin} {margin} ylo yhi",
            f"{float(z.min() - margin)!r} {float(z.max() + margin)!r} zlo zhi",
            "",
            "Atoms # sphere",
            "",
        ]
        density = dict(self.beads)["density"]
        lines += [f"{i + 1} 1 {d!r} {density!r} 0 0 {zi!r}" for i, zi in enumerate(z.tolist())]
        lines.append("")
        return "\n".join(lines)

    def input_script(self, dt, n_steps, every, dump="dump.column") -> str:
        """The LAMMPS input: ``n_steps`` of ``dt`` (in units of T), a dump every ``every`` steps."""
        n = self.n_grains
        return "\n".join(
            [
                "units si",
                "atom_style sphere",
                "atom_modify map array",
                "boundary f f f",
                "comm_modify vel yes",
                "read_data column.data",
                # the mass exactly as the project's (read_data's density gives it only to rounding)
                f"set type 1 mass {self.units.mass!r}",
                f"group wall id {n + 1}",
                "group beads subtract all wall",
                "group top id 1",
                f"velocity top set 0 0 {-float(self.speed)!r} units box",
                # Hertz only (kt = 0, gamma_n = gamma_t = 0, xmu = 0), or with normal damping
                *(
                    dashpot_pair_lines(self.eta, dict(self.beads))
                    if self.eta
                    else pair_lines(self.kn, self.damping, dict(self.beads), self.units.mass)
                ),
                f"neighbor {self.radius!r} bin",
                "neigh_modify every 1 delay 0 check yes",
                "fix integrate beads nve",
                f"fix gravity beads gravity {G!r} vector 0 0 -1",
                f"timestep {float(dt * self.units.time)!r}",
                f"dump out beads custom {every} {dump} id z vz",
                "dump_modify out format float %.17g sort id",
                f"thermo {n_steps}",
                f"run {n_steps}",
                "",
            ]
        )

    def run(self, dt, times, workdir, binary=None, timeout=600):
        """Run LAMMPS to ``times`` (units of T, multiples of a common number of steps of ``dt``)
        in ``workdir``; return (w, v) in the paper's units, shape (len(times), N), and the
        Loop time LAMMPS reports (s)."""
        times = np.asarray(times, dtype=float)
        steps = np.rint(times / dt).astype(int)
        every = int(np.gcd.reduce(steps))
        if not np.allclose(steps * dt, times, rtol=1e-12, atol=0) or every < 1:
            raise ValueError(f"times={times} are not whole numbers of steps of dt={dt}")
        script = self.input_script(dt, int(steps[-1]), every)
        log = run_lammps(script, workdir, binary, timeout, files={"column.data": self.data_file()})
        frames = read_dump(Path(workdir, "dump.column"), self.n_grains)
        z0 = self.static_z[:-1]
        scale = self.speed * self.units.time
        w, v = [], []
        for step in steps:
            z, vz = frames[int(step)]
            w.append(self.initial_w() - (z - z0) / scale)
            v.append(-vz / self.speed)
        return np.array(w), np.array(v), loop_time(log)


def run_lammps(script, workdir, binary=None, timeout=600, files=None):
    """Write ``script`` (as in.lammps) and ``files`` ({name: text}) into ``workdir``, run it
    serially and return the log; a failed run raises RuntimeError with the log's end.
    (Open MPI's default messaging layer probes for network hardware at start, 0.3 s; one
    process needs none of it: ob1.)"""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for name, text in {"in.lammps": script, **(files or {})}.items():
        (workdir / name).write_text(text)
    done = subprocess.run(
        [binary or lammps_binary(), "-in", "in.lammps", "-log", "log.lammps", "-screen", "none", "-nocite"],
        cwd=workdir,
        env={**os.environ, "OMP_NUM_THREADS": "1", "OMPI_MCA_pml": os.environ.get("OMPI_MCA_pml", "ob1")},
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    if done.returncode != 0:
        tail = log[-3000:] + done.stderr
        raise RuntimeError(f"LAMMPS failed (exit {done.returncode}) in {workdir}:\n{tail}")
    return log


def pair_force(pair_lines, radius, overlaps, workdir, binary=None):
    """Pairs of beads of ``radius`` (m) at rest, side by side, each pressed together by about
    one of ``overlaps`` (m), under the pair style of ``pair_lines`` (pair_style, pair_coeff),
    no gravity: LAMMPS's force on each upper bead at step 0 (N) and the overlap of the float64
    positions (m), as arrays."""
    uppers = [float(2 * radius - overlap) for overlap in overlaps]
    spacing = 4 * radius
    beads = []
    for k, upper in enumerate(uppers):
        beads += [f"create_atoms 1 single {k * spacing!r} 0 0 units box"]
        beads += [f"create_atoms 1 single {k * spacing!r} 0 {upper!r} units box"]
    script = "\n".join(
        [
            "units si",
            "atom_style sphere",
            "boundary f f f",
            "comm_modify vel yes",
            f"region box block {-spacing!r} {len(uppers) * spacing!r} -0.1 0.1 -0.1 0.1 units box",
            "create_box 1 box",
            *beads,
            f"set group all diameter {float(2 * radius)!r}",
            "set group all density 7800",
            *pair_lines,
            "fix integrate all nve",
            "dump out all custom 1 dump.force id fz",
            "dump_modify out format float %.17g sort id",
            "run 0",
            "",
        ]
    )
    run_lammps(script, workdir, binary)
    rows = Path(workdir, "dump.force").read_text().splitlines()[9 : 9 + 2 * len(uppers)]
    forces = np.array([float(row.split()[1]) for row in rows[1::2]])
    return forces, np.array([float(2 * Fraction(radius) - Fraction(upper)) for upper in uppers])


def collision(speed, damping, frozen, dt, duration, workdir, binary=None, beads=STEEL_10MM, eta=0.0):
    """A head-on collision in LAMMPS, no gravity: the upper of two touching beads (``beads``:
    STEEL_10MM's keys) falls on the lower at ``speed`` (m/s); ``frozen``: the lower one is not
    integrated (the column's wall bead). ``dt`` and ``duration`` in units of T. Returns the
    rebound ratio e = (v_upper - v_lower) / speed after ``duration``. ``eta`` > 0: a dashpot
    (kg/s, :func:`dashpot_pair_lines`) instead of the viscoelastic ``damping``."""
    units = bead_units(**beads, g=G)
    diameter = float(beads["diameter"])
    script = "\n".join(
        [
            "units si",
            "atom_style sphere",
            "atom_modify map array",
            "boundary f f f",
            "comm_modify vel yes",
            f"region box block {-diameter!r} {diameter!r} {-diameter!r} {diameter!r} {-diameter!r} "
            f"{4 * diameter!r} units box",
            "create_box 1 box",
            "create_atoms 1 single 0 0 0 units box",
            f"create_atoms 1 single 0 0 {diameter!r} units box",
            f"set group all diameter {diameter!r}",
            f"set group all density {float(beads['density'])!r}",
            f"set type 1 mass {units.mass!r}",
            "group upper id 2",
            f"velocity upper set 0 0 {-float(speed)!r} units box",
            *(
                dashpot_pair_lines(eta, beads)
                if eta
                else pair_lines(damping=damping, beads=beads, mass=units.mass)
            ),
            f"neighbor {0.5 * diameter!r} bin",
            "neigh_modify every 1 delay 0 check yes",
            "fix integrate upper nve" if frozen else "fix integrate all nve",
            f"timestep {float(dt * units.time)!r}",
            f"run {int(round(duration / dt))}",
            "dump out all custom 1 dump.velocity id vz",
            "dump_modify out format float %.17g sort id",
            "run 0",
            "",
        ]
    )
    run_lammps(script, workdir, binary)
    rows = Path(workdir, "dump.velocity").read_text().splitlines()[9:11]
    lower, upper = (float(row.split()[1]) for row in rows)
    return (upper - lower) / speed


def read_dump(path, n_atoms):
    """{step: (z, vz)} of a ``dump custom ... id z vz`` sorted by id."""
    frames = {}
    lines = Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            body = np.array([row.split() for row in lines[i + 9 : i + 9 + n_atoms]], dtype=float)
            frames[step] = body[:, 1], body[:, 2]
            i += 9 + n_atoms
        else:
            i += 1
    return frames


def loop_time(log) -> float:
    """The last 'Loop time of X on P procs' in a LAMMPS log (the run loop, without setup)."""
    found = re.findall(r"Loop time of ([0-9.eE+-]+) on", log)
    return float(found[-1]) if found else float("nan")
