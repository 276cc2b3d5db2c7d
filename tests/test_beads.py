"""Viscoelastic beads: the coefficient of restitution of the Kuwabara-Kono contact, its inverse,
the shipped materials and their checks.

References independent of the code under test: the series of Ramirez, Poschel, Brilliantov and
Schwager, Phys. Rev. E 60, 4465 (1999), e = 1 - C1 X + C2 X^2 - ..., with C1 and C2 in closed
form (their published values 1.15344 and 0.79826); the collision integrated here in SI units
straight from the contact law (no scaling, the time as the variable); Hertz's stiffness from
the effective modulus and radius; the static balance K Delta_1^(3/2) = m g.
"""

import copy

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp
from scipy.special import gamma as gamma_function
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from conftest import ROOT
from granular_column.errors import ConfigError
from granular_column.models.beads import (
    STEEL_10MM,
    bead,
    bead_units,
    check_materials,
    check_restitution,
    material_units,
    restitution_note,
)
from granular_column.models.restitution import damping_for_restitution, restitution, scaled_restitution

SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
MATERIALS = CONFIG["materials"]
RESTITUTION = CONFIG["restitution"]
BEADS = {name: bead(MATERIALS[name], RESTITUTION[name]) for name in MATERIALS}

# Ramirez et al. (1999), alpha = 3/2
C1 = np.sqrt(np.pi) * gamma_function(3 / 5) / (2 ** (1 / 5) * 5 ** (2 / 5) * gamma_function(21 / 10))
C2 = 3 / 5 * C1**2

STEEL = bead_units(**STEEL_10MM)
K, M_EFF = STEEL.stiffness, STEEL.mass / 2  # two 10 mm steel beads


def series_variable(damping, speed):
    """X = (3/2) A (K / m_eff)^(2/5) v^(1/5): the expansion variable of Ramirez et al."""
    return 1.5 * damping * (K / M_EFF) ** 0.4 * speed**0.2


def damping_at(x, speed=1.0):
    return x / series_variable(1.0, speed)


def collide(speed, damping, stiffness=K, reduced_mass=M_EFF, rtol=1e-12):
    """The collision in SI units from the contact law: (e, overlap where the force vanishes,
    peak overlap of the elastic collision)."""
    peak = (5 * reduced_mass * speed**2 / (4 * stiffness)) ** 0.4  # (1/2) m v^2 = (2/5) K d^(5/2)

    def force(t, y):
        d = max(y[0], 0.0)
        return stiffness * d**1.5 + 1.5 * damping * stiffness * np.sqrt(d) * y[1]

    def rhs(t, y):
        return [y[1], -max(force(t, y), 0.0) / reduced_mass]

    def ends(t, y):
        return force(t, y) if y[1] < 0 else 1.0

    ends.terminal, ends.direction = True, -1
    sol = solve_ivp(
        rhs,
        (0.0, 20 * peak / speed),
        [0.0, speed],
        method="DOP853",
        rtol=rtol,
        atol=[1e-14 * peak, 1e-14 * speed],
        events=ends,
    )
    d_end, v_end = sol.y_events[0][0]
    return -v_end / speed, d_end, peak


def loglog_slope(x, y):
    return np.polyfit(np.log(x), np.log(y), 1)[0]


# --- the restitution of the viscoelastic contact -------------------------------------------
def test_series_constants_are_the_published_ones():
    assert C1 == pytest.approx(1.15344, abs=1e-5)
    assert C2 == pytest.approx(0.79826, abs=1e-5)


XS = np.geomspace(5e-4, 1e-2, 8)  # the residuals: 1e-10 .. 5e-7, the solves: 1e-15


def test_without_the_clamp_the_two_term_series_holds_to_third_order():
    """Ramirez et al. end the collision at zero overlap (the force turns attractive before):
    clamp=False. The residual of their two terms is O(X^3): residual / X^3 is constant."""
    e = np.array([restitution(1.0, damping_at(x), K, M_EFF, clamp=False) for x in XS])
    ratio = (e - (1 - C1 * XS + C2 * XS**2)) / XS**3
    assert np.ptp(ratio) < 0.02 * np.abs(ratio).max()  # -0.522 .. -0.519
    assert ratio.mean() == pytest.approx(-0.52, abs=0.01)
    assert loglog_slope(XS, -ratio * XS**3) == pytest.approx(3.0, abs=0.01)


def test_the_clamp_adds_a_term_of_order_x_to_the_five_halves():
    """The clamped collision (beads part where the force vanishes) is more elastic than the
    series by 0.2665 X^(5/2) + ...: its two-term residual is O(X^(5/2)), not O(X^3)."""
    clamped = np.array([restitution(1.0, damping_at(x), K, M_EFF) for x in XS])
    free = np.array([restitution(1.0, damping_at(x), K, M_EFF, clamp=False) for x in XS])
    ratio = (clamped - free) / XS**2.5
    assert np.all(clamped > free)
    assert ratio == pytest.approx(0.2665, rel=0.02)  # 0.2665 .. 0.2621
    assert loglog_slope(XS, clamped - free) == pytest.approx(2.5, abs=0.01)
    third_order = (clamped - (1 - C1 * XS + C2 * XS**2)) / XS**3
    assert third_order.max() > 3 * third_order.min() > 0  # not O(X^3): 11.4 .. 2.1


def test_losses_grow_as_the_fifth_root_of_the_speed():
    """At small A, 1 - e = C1 X (1 - (C2/C1) X) with X ~ v^(1/5): slope 1/5 over two decades."""
    speeds = np.geomspace(0.01, 1.0, 9)
    damping = damping_at(1e-4)
    loss = np.array([1 - restitution(v, damping, K, M_EFF) for v in speeds])
    assert loglog_slope(speeds, loss) == pytest.approx(0.2, abs=2e-4)
    assert loss == pytest.approx(C1 * series_variable(damping, speeds), rel=3e-4)


@pytest.mark.parametrize("x", [1e-3, 0.1, 1.0])
def test_the_scaled_collision_matches_the_collision_in_si_units(x):
    e_ref, _, _ = collide(0.3, damping_at(x, 0.3))
    assert restitution(0.3, damping_at(x, 0.3), K, M_EFF) == pytest.approx(e_ref, abs=1e-9)


def test_e_depends_on_a_v_to_the_fifth_and_k_and_m_through_one_number():
    """A (K / m)^(2/5) v^(1/5) fixed: the same e for other speeds, stiffnesses and masses."""
    ref = restitution(1.0, 2e-7, K, M_EFF)
    assert restitution(32.0, 2e-7 / 2, K, M_EFF) == pytest.approx(ref, abs=1e-13)
    assert restitution(1.0, 2e-7 / 4, 32 * K, M_EFF) == pytest.approx(ref, abs=1e-13)
    assert restitution(1.0, 2e-7 * 4, K, 32 * M_EFF) == pytest.approx(ref, abs=1e-13)
    assert restitution(1.0, 0.0, K, M_EFF) == 1.0


def test_with_a_large_damping_the_beads_part_before_the_overlap_closes():
    """A ~ the collision time: the force returns to 0 at a finite overlap, where the beads part
    with e > 0; letting the force pull (no clamp) costs more energy."""
    damping = damping_at(1.5)
    e_ref, overlap_at_parting, peak = collide(1.0, damping)
    assert overlap_at_parting > 0.2 * peak
    e = restitution(1.0, damping, K, M_EFF)
    assert e == pytest.approx(e_ref, abs=1e-9)
    assert 0.05 < e < 0.5
    assert restitution(1.0, damping, K, M_EFF, clamp=False) < e


@pytest.mark.parametrize("e", [0.05, 0.5, 0.85, 0.97, 0.9999])
@pytest.mark.parametrize("speed", [0.01, 1.0])
def test_inverse_round_trip(e, speed):
    damping = damping_for_restitution(e, speed, K, M_EFF)
    assert damping > 0
    assert restitution(speed, damping, K, M_EFF) == pytest.approx(e, abs=1e-10)


def test_e_falls_with_the_damping_number():
    gammas = np.geomspace(1e-4, 1e3, 15)
    e = np.array([scaled_restitution(g) for g in gammas])
    assert np.all(np.diff(e) < 0) and e[0] < 1 and e[-1] > 0


# --- bad input -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "named"),
    [
        (lambda: restitution(0.0, 1e-7, K, M_EFF), "speed=0.0"),
        (lambda: restitution(1.0, -1e-7, K, M_EFF), "damping=-1e-07"),
        (lambda: restitution(1.0, 1e-7, float("nan"), M_EFF), "stiffness=nan"),
        (lambda: restitution(1.0, 1e-7, K, M_EFF, alpha=1.0), "alpha=1.0"),
        (lambda: restitution(True, 1e-7, K, M_EFF), "speed=True"),
        (lambda: restitution(1.0, 1e-7, K, M_EFF, clamp="yes"), "clamp='yes'"),
        (lambda: damping_for_restitution(1.0, 1.0, K, M_EFF), "restitution=1.0"),
        (lambda: damping_for_restitution(0.0, 1.0, K, M_EFF), "restitution=0.0"),
        (lambda: damping_for_restitution(1e-7, 1.0, K, M_EFF), "restitution=1e-07 is not reachable"),
        (lambda: damping_for_restitution(0.9, -1.0, K, M_EFF), "speed=-1.0"),
    ],
)
def test_bad_input_raises_a_config_error_naming_the_value(call, named):
    with pytest.raises(ConfigError, match=named.replace("(", r"\(")) as caught:
        call()
    assert isinstance(caught.value, ValueError)


def changed(name, key, value, block=MATERIALS):
    block = copy.deepcopy(block)
    if value is None:
        del block[name][key]
    else:
        block[name][key] = value
    return block


@pytest.mark.parametrize(
    ("name", "key", "value", "named"),
    [
        ("glass", "poisson_ratio", 0.6, "config['materials']['glass']['poisson_ratio']=0.6"),
        ("brass", "density", "heavy", "config['materials']['brass']['density']='heavy'"),
        ("brass", "diameter", None, "config['materials']['brass']: missing keys ['diameter']"),
        (
            "glass",
            "colour",
            "green",
            "config['materials']['glass']: missing keys [], unknown keys ['colour']",
        ),
        (
            "steel",
            "restitution",
            0.85,
            "config['materials']['steel']: missing keys [], unknown keys ['restitution']",
        ),
        (
            "steel",
            "sources",
            {"density": "a book"},
            "config['materials']['steel']['sources'] must give a source",
        ),
    ],
)
def test_check_materials_names_the_material_and_key(name, key, value, named):
    with pytest.raises(ConfigError, match=named.replace("[", r"\[").replace("(", r"\(")):
        check_materials(changed(name, key, value))


@pytest.mark.parametrize(
    ("name", "key", "value", "named"),
    [
        ("steel", "value", 1.0, "config['restitution']['steel']['value']=1.0"),
        ("steel", "value", 0.0, "config['restitution']['steel']['value']=0.0"),
        ("ptfe", "speed", 0.0, "config['restitution']['ptfe']['speed']=0.0"),
        ("glass", "speed", -1.0, "config['restitution']['glass']['speed']=-1.0"),
        ("steel", "value", 1e-7, "config['restitution']['steel']['value']=1e-07 is not reachable"),
        ("brass", "source", "", "config['restitution']['brass']['source'] must be a citation or 'assumed'"),
        ("brass", "source", None, "config['restitution']['brass']: missing keys ['source']"),
    ],
)
def test_check_restitution_names_the_material_and_key(name, key, value, named):
    with pytest.raises(ConfigError, match=named.replace("[", r"\[").replace("(", r"\(")):
        check_restitution(changed(name, key, value, RESTITUTION), sorted(RESTITUTION))


def test_a_material_with_losses_needs_a_restitution():
    with pytest.raises(ConfigError, match=r"config\['restitution'\] has no entry for \['tin'\]"):
        check_restitution(RESTITUTION, ["steel", "tin"])


def test_an_assumed_restitution_says_so_and_a_cited_one_names_its_source():
    assert restitution_note(RESTITUTION["steel"]) == "e = 0.85 at 1 m/s, assumed"
    cited = {"value": 0.93, "speed": 0.5, "source": "my drop test, 2026"}
    assert restitution_note(cited) == "e = 0.93 at 0.5 m/s, from my drop test, 2026"
    # every shipped e is assumed (config.yaml says why): no table may present one as measured
    assert {entry["source"] for entry in RESTITUTION.values()} == {"assumed"}


def test_the_schema_checks_the_materials_block():
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    validate(copy.deepcopy(config), SCHEMA)
    config["materials"]["glass"]["poisson_ratio"] = 0.6
    with pytest.raises(WorkflowError):
        validate(config, SCHEMA)
    with pytest.raises(ConfigError, match="must map material names"):
        check_materials({})


# --- the shipped materials -----------------------------------------------------------------
def test_the_shipped_materials_pass_their_checks():
    assert {"steel", "brass", "glass", "ptfe"} <= set(MATERIALS)
    check_materials(MATERIALS)
    check_restitution(RESTITUTION, sorted(MATERIALS))


def test_shipped_steel_is_the_nonlinear_scenes_beads():
    axis = yaml.safe_load((ROOT / "config.yaml").read_text())["nonlinear"]["axis_material"]
    assert axis == "steel"
    steel = BEADS["steel"]
    assert {k: steel[k] for k in STEEL_10MM} == STEEL_10MM
    units = material_units(steel)
    assert (units.stiffness, units.overlap, units.time) == (STEEL.stiffness, STEEL.overlap, STEEL.time)


@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_units_of_each_shipped_material(name):
    material = BEADS[name]
    units = material_units(material)
    radius = material["diameter"] / 2
    modulus = material["youngs_modulus"] / (2 * (1 - material["poisson_ratio"] ** 2))  # E* of the pair
    assert units.stiffness == pytest.approx(4 / 3 * modulus * np.sqrt(radius / 2), rel=1e-14)
    assert units.mass == pytest.approx(material["density"] * 4 / 3 * np.pi * radius**3, rel=1e-14)
    assert units.stiffness * units.overlap**1.5 == pytest.approx(units.mass * 9.81, rel=1e-13)
    assert units.time**-2 == pytest.approx(1.5 * units.stiffness * units.overlap**0.5 / units.mass, rel=1e-13)
    assert units.tau == units.damping / units.time
    assert units.epsilon(material["impact_speed"]) == pytest.approx(
        material["impact_speed"] * units.time / units.overlap, rel=1e-14
    )


@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_each_shipped_material_reproduces_its_restitution(name):
    material = BEADS[name]
    units = material_units(material)
    speed, e = material["impact_speed"], material["restitution"]
    assert restitution(speed, units.damping, units.stiffness, units.mass / 2) == pytest.approx(e, abs=1e-10)
    e_ref, _, _ = collide(speed, units.damping, units.stiffness, units.mass / 2)
    assert e_ref == pytest.approx(e, abs=1e-9)
    assert 0 < units.tau < 1


def test_elastic_beads_have_no_damping():
    assert STEEL.damping == 0.0 and STEEL.tau == 0.0


@pytest.mark.slow
def test_the_restitution_table_is_what_the_solver_gives_and_its_inverse_is_close():
    """restitution_table.py is tabulate()'s output (regenerated, not edited), and the fast
    inverse it gives agrees with the exact one to 2e-7 in A across shipped-like e."""
    from granular_column.models import restitution as r
    from granular_column.models.restitution_table import RESTITUTION

    assert list(RESTITUTION) == r.tabulate()
    for e in (0.5, 0.8, 0.85, 0.9, 0.97, 0.99, 0.999):
        exact = r.damping_for_restitution(e, 1.0, K, M_EFF)
        assert r.damping_for_restitution(e, 1.0, K, M_EFF, exact=False) == pytest.approx(exact, rel=2e-7)
    assert r.tabulated_damping_number(1 - 1e-9) is None  # outside the table: the exact inverse
    assert r.damping_for_restitution(1 - 1e-9, 1.0, K, M_EFF, exact=False) == r.damping_for_restitution(
        1 - 1e-9, 1.0, K, M_EFF
    )


def test_importing_the_bead_units_needs_no_scipy():
    import subprocess
    import sys

    code = "import sys, granular_column.models.beads; print('scipy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
