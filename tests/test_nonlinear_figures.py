"""Figs 9-11 on small synthetic tables: every region, line and trace end is named on the figure,
Fig 10 has no contact losses, and the keys use the house font."""

import inspect

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from granular_column.plotting import nonlinear as nonlinear_plots  # noqa: E402
from granular_column.plotting import validity as validity_plots  # noqa: E402
from granular_column.plotting.style import STYLE  # noqa: E402

EPSILONS = [0.01, 1.0, 100.0, 1e4]


def texts(fig):
    """Every piece of text on the figure: its texts, titles, axis labels and keys."""
    found = [t.get_text() for t in fig.findobj(matplotlib.text.Text)]
    return "\n".join(found)


@pytest.fixture
def validity_tables():
    """A map's inputs: each epsilon's track from its first output (deeper for a stronger
    kick) to depth 5000, its error from the kick growing with epsilon; the decay law from
    depth 100, deeper or nowhere for the strong kicks; the top contacts open at 1e4."""
    rows = []
    for e in EPSILONS:
        t = np.arange(10.0, 400.0, 10.0)
        z = (12.0 + 3 * np.log10(e / 0.01)) * (t / 10.0) ** 1.2
        rows.append(pd.DataFrame({"t": t, "z_v": z, "error": np.full(t.size, 2e-3 * e**0.5), "epsilon": e}))
    compared = pd.concat(rows, ignore_index=True)
    validity = pd.DataFrame(
        {
            "epsilon": EPSILONS,
            "decay_depth_0.01": [100.0, 100.0, 800.0, np.inf],
            "decay_depth_0.1": [100.0, 100.0, 300.0, 2000.0],
            "deepest": compared.groupby("epsilon")["z_v"].max().to_numpy(),
            "opening_depth": [0, 0, 3, 10],
        }
    )
    return compared, validity


def test_the_validity_map_takes_no_losses():
    assert "losses" not in inspect.signature(validity_plots.validity_map).parameters
    assert not hasattr(nonlinear_plots, "validity_map")


def test_every_region_of_the_validity_map_is_named_on_it(validity_tables):
    compared, validity = validity_tables
    fig = validity_plots.validity_map(compared, validity, [0.01, 0.1], 6.8e-4, beads="10 mm steel beads")
    fig.canvas.draw()  # the labels along the lines take their angle when drawn
    ax = fig.axes[0]
    assert ax.get_legend() is None and not fig.legends
    words = texts(fig)
    for region in (
        "not measured",  # above each track's first peak
        "linear model within 1 % of the\nHertz run, from the kick on",
        "linear model from the kick within 1–10 %",
        "off by more than 10 %",
        "contacts open",
        "Table I's decay law within 1 %\nbelow this depth",
        "Table I's decay law within 10 %\nbelow this depth",
        "checked\nfrom depth 100 on",
        "▸ at the right edge",  # the 1 % law at epsilon = 1e4
        "impact speed [m/s], 10 mm steel beads",
    ):
        assert region in words, region
    along = [a for a in ax.texts if isinstance(a, validity_plots.AlongLine)]
    assert len(along) == 2 and all(np.isfinite(a.get_rotation()) for a in along)
    plt.close(fig)


def test_the_grey_covers_what_the_shades_leave_blank():
    # contourf draws a cell only if its four corners are measured: the band between two
    # tracks is blank down to the grid depth at or below both first peaks
    z = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    assert validity_plots.unmeasured_edge(z, np.array([1.5, 3.5, 2.0])).tolist() == [4.0, 4.0]
    compared = pd.DataFrame(
        {"epsilon": [1, 1, 2, 2], "z_v": [1.5, 5.0, 3.5, 5.0], "error": [1e-3, 1e-3, 0.2, 0.2]}
    )
    epsilons, error, first = validity_plots.kick_error(compared, z)
    assert first.tolist() == [1.5, 3.5] and np.isnan(error[1, :3]).all() and np.isfinite(error[1, 3:]).all()


def sensor_tables(epsilons, stop=None):
    """Sensor traces of gaussian pulses (narrower and earlier for larger epsilon) at grains
    10 and 100, kept from 2 rise times before to 4 after the force maximum, or to ``stop``."""
    traces, maxima = {}, []
    for e in epsilons:
        parts = []
        for n in (10, 100):
            width = 2.0 / (1 + np.log10(e / epsilons[0] + 1))
            t_max = 5.0 * n**0.8 / (1 + 0.1 * np.log10(e / epsilons[0] + 1))
            rise = width * np.sqrt(2 * np.log(100))
            t = np.arange(t_max - 2 * rise, min(t_max + 4 * rise, stop or np.inf), 0.02)
            pulse = np.exp(-0.5 * ((t - t_max) / width) ** 2)
            parts.append(pd.DataFrame({"t": t, "n": n, "force": 1.5 * e * pulse, "v": 0.4 * pulse}))
            maxima.append(
                {"epsilon": e, "n": n, "force_max": 1.5 * e, "t_force": t_max, "v_max": 0.4, "t_v": t_max}
            )
        traces[e] = pd.concat(parts, ignore_index=True)
    return traces, pd.DataFrame(maxima)


def test_every_trace_end_is_explained_and_the_keys_use_the_house_font():
    traces, maxima = sensor_tables([0.01, 30.0, 300.0])
    fig = nonlinear_plots.sensor_traces(traces, maxima, 1.5, record_end="the run stops")
    words = texts(fig)
    assert "rise times (from 1 % of the maximum to it) after its force maximum" in words
    assert "the run stops" not in words  # no trace is cut short
    for legend in fig.legends:
        for text in legend.get_texts():
            assert text.get_fontname() == STYLE["font.family"]
            assert text.get_fontsize() == STYLE["legend.fontsize"]
    colors = {line.get_color() for line in fig.axes[0].lines if len(line.get_xdata()) > 2}
    assert len(colors) == 3  # one colour per epsilon
    plt.close(fig)


def test_a_trace_cut_by_the_record_says_so():
    # the linear limit's record at grain 100 stops 3 rise times early (its maximum near t = 199)
    traces, maxima = sensor_tables([0.01, 300.0], stop=205.0)

    def ends_early(e, n):
        t_force = maxima[(maxima["epsilon"] == e) & (maxima["n"] == n)]["t_force"].iloc[0]
        return nonlinear_plots._ends_early(traces[e][traces[e]["n"] == n]["t"].to_numpy(), t_force)

    assert ends_early(0.01, 100) and not ends_early(0.01, 10) and not ends_early(300.0, 100)
    fig = nonlinear_plots.sensor_traces(traces, maxima, 1.5, record_end="the run stops")
    assert "the trace ends before that: the run stops" in texts(fig)
    plt.close(fig)


def test_fig9_names_both_decay_laws():
    depth = np.geomspace(12, 9000, 60)
    compared = pd.concat(
        [
            pd.DataFrame({"z_v": depth, "v_max": 0.41 * (depth / 12) ** -0.25 * (1 + 0.01 * e), "epsilon": e})
            for e in (1.0, 100.0)
        ]
    )
    linear = pd.DataFrame({"z_v": depth, "v_max": 0.41 * (depth / 12) ** -0.25})
    crossover = pd.DataFrame(
        [{"criterion": "decay", "tolerance": 0.1, "exponent": np.nan, "prefactor": np.nan}]
    )
    fig = nonlinear_plots.peak_velocity(compared, linear, crossover, 1.5, paper_beta2=0.268)
    words = texts(fig)
    assert r"long-wave theory: $\beta_2 = (\alpha+3)/(12\alpha)$ = 0.250" in words
    assert r"Table I: $\beta_2$ = 0.268" in words
    plt.close(fig)
