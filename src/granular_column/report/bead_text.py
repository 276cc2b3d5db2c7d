"""One bead's answer (:func:`granular_column.report.bead.bead_answer`) and its text.

:class:`BeadAnswer` holds the bead's inputs, units, (epsilon, tau) and what the maps say
(:mod:`granular_column.report.bead_maps`), with ``verify`` also the direct runs
(:class:`granular_column.scenes.bead_check.Direct`); ``summary()`` says in words which effect
sets the decay at which depths, ``markdown()`` and ``record()`` are for files.
"""

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from granular_column.report.bead_maps import (
    DECAY_FROM,
    DECAY_TOLERANCES,
    INTERP_SAFETY,
    MAP_LAW,
    ON_GRID,
    RESOLUTION_GRAINS,
    Depth,
    direct_depth,
    grains_text,
    length_text,
)

if TYPE_CHECKING:  # the direct runs' module loads the solvers: imported where they run
    from granular_column.scenes.bead_check import Direct


@dataclass(frozen=True)
class BeadAnswer:
    """One bead's answer: its inputs (SI units), the law, its units (T s, Delta_1 m, the
    velocity unit m/s), epsilon and tau (for the dashpot its gamma); ``decay`` {tolerance: Depth}
    (10^6 grains) and ``shallow_decay`` (10^4 grains) of Table I's decay law; ``loss`` (a Depth)
    at ``tolerance``; ``direct`` (a :class:`Direct` with verify, else None)."""

    inputs: dict
    law: str
    tolerance: float
    time: float
    overlap: float
    velocity: float
    epsilon: float
    tau: float
    decay: dict
    shallow_decay: dict
    loss: Depth
    direct: "Direct | None" = None

    # -- words --
    def summary(self) -> str:
        """Which effect sets the decay at which depths, in words (depths in grains and metres)."""
        lines = [self._beads_line(), self._units_line(), self._loss_line(), self._decay_line()]
        lines += [self._verdict(tol) for tol in DECAY_TOLERANCES]
        if self.direct is not None:
            lines.extend(self._direct_lines())
        return "\n".join(lines)

    def _beads_line(self):
        p = self.inputs
        return (
            f"Beads: E = {p['youngs_modulus'] / 1e9:.4g} GPa, nu = {p['poisson_ratio']:g}, "
            f"rho = {p['density']:g} kg/m^3, d = {length_text(p['diameter'])}; restitution e = "
            f"{p['restitution']:g} at {p['restitution_speed']:g} m/s; impact at {p['impact_speed']:g} m/s."
        )

    def _units_line(self):
        damping = "tau = A/T" if self.law == MAP_LAW else "gamma = alpha eta T/m"
        return (
            f"Units: Delta_1 = {self.overlap * 1e9:.4g} nm, T = {self.time * 1e6:.4g} us, Delta_1/T = "
            f"{self.velocity * 1e3:.4g} mm/s: epsilon = V T/Delta_1 = {self.epsilon:.4g}, "
            f"{damping} = {self.tau:.4g} ({self.law.replace('_', '-')} losses)."
        )

    def _loss(self):
        """The loss depth the verdict uses: the map's, or outside it the direct run's."""
        if self.loss.kind == "outside" and self.direct is not None:
            return direct_depth(self.direct.loss.get(self.tolerance), self.direct.loss_deepest)
        return self.loss

    def _loss_line(self):
        loss, d = self._loss(), self.inputs["diameter"]
        what = f"The losses change the peak velocity by more than {100 * self.tolerance:g} %"
        source = ""
        if loss is not self.loss:
            source = " (direct run: " + (
                "the bead lies outside the loss map)"
                if self.law == MAP_LAW
                else f"no loss map for {self.law})"
            )
        if loss.kind == "outside":
            return f"{what}: (epsilon, tau) lies outside the loss map."
        if loss.kind == "from the top":
            return f"{what} from the top{source}."
        if loss.kind == "unknown":
            return f"{what}: the loss map cannot say where (a cell around the point is missing)."
        return f"{what} beyond depth {loss.text(d)}{source}."

    def _decay_line(self):
        d = self.inputs["diameter"]
        parts = []
        for tol in DECAY_TOLERANCES:
            decay = self.decay.get(tol, Depth("outside"))
            pct = f"within {100 * tol:g} %"
            if decay.kind == "outside":
                parts.append(f"{pct}: epsilon outside the validity map")
            elif decay.kind == "beyond":
                miss = f", off by up to {100 * decay.miss:.1f} %" if np.isfinite(decay.miss) else ""
                parts.append(f"{pct} at no depth of {decay.deepest:.0f} grains{miss}")
            else:
                first = ", the shallowest depth checked" if self._first_checked(decay) else ""
                parts.append(f"{pct} below depth {decay.text(d)}{first}")
        deepest = max((x.deepest for x in self.decay.values() if np.isfinite(x.deepest)), default=np.nan)
        where = (
            f"its validity map compared to depth {deepest:.0f}"
            if np.isfinite(deepest)
            else "its validity map"
        )
        return f"Table I's decay law (the conservative column, {where}) holds " + "; ".join(parts) + "."

    @staticmethod
    def _first_checked(decay):
        return decay.value <= DECAY_FROM * (1 + ON_GRID)

    def _verdict(self, tol):
        """Which effect sets the decay at which depths, at the decay law's ``tol``."""
        decay, loss, d = self.decay.get(tol, Depth("outside")), self._loss(), self.inputs["diameter"]
        pct = f"{100 * tol:g} %"
        if decay.kind == "outside" or loss.kind in ("outside", "unknown"):
            return f"Within {pct}: the maps cannot tell which effect comes first."
        if decay.kind == "beyond":
            return (
                f"Within {pct}: Table I's law holds at no depth, even without the losses; they take over "
                f"{'from the top' if loss.kind == 'from the top' else 'at depth ' + loss.text(d)}."
            )
        start, checked = decay.value, self._first_checked(decay)
        since = f"from depth {grains_text(start)}" + (" (where it is first checked)" if checked else "")
        if loss.kind in ("from the top", "above") or loss.high <= start:
            first = "from the top" if loss.kind == "from the top" else f"at depth {grains_text(loss.value)}"
            if loss.kind == "above":
                first = f"above depth {grains_text(loss.high)}"
            return (
                f"Within {pct}: the losses take over {first}, before Table I's law holds at "
                f"{grains_text(start)}: Table I describes these beads nowhere"
                + (" it is checked." if checked else ".")
            )
        if loss.kind == "beyond":
            return (
                f"Within {pct}: Table I's law holds {since} to beyond the loss map's reach "
                f"({loss.text(d)}), where the losses still change the peak by less than "
                f"{100 * self.tolerance:g} %."
            )
        if loss.low > start:
            return (
                f"Within {pct}: Table I's law holds {since} to {grains_text(loss.value)}, "
                f"where the losses take over."
            )
        return (
            f"Within {pct}: the losses take over at depth {loss.text(d)}, about where Table I's law starts "
            f"to hold ({grains_text(start)}): the map cannot tell which comes first."
        )

    def _direct_lines(self):
        r = self.direct
        d = self.inputs["diameter"]
        lines = ["Direct runs (--verify):"]
        for tol in sorted(r.loss):
            direct = direct_depth(r.loss[tol], r.loss_deepest)
            where = "from the top" if direct.kind == "from the top" else f"beyond depth {direct.text(d)}"
            line = f"  losses > {100 * tol:g} % {where} (N = {r.loss_grains})"
            if np.isclose(tol, self.tolerance):
                line += f"; the map: {self.loss.text(d)}" + self._difference(self.loss, r.loss[tol])
            lines.append(line)
        lines.append(f"  {r.loss_wall_s:.1f} s for the damped run and its twin.")
        if r.decay:
            for tol in sorted(r.decay):
                direct = direct_depth(r.decay[tol], r.decay_deepest, miss=r.decay_tail)
                mapped = self.shallow_decay.get(tol, Depth("outside"))
                law = f"  Table I's law within {100 * tol:g} %"
                if direct.kind == "beyond":
                    law += (
                        f" at no depth of {r.decay_grains} grains (off by up to {100 * r.decay_tail:.1f} %)"
                    )
                else:
                    law += f" below depth {direct.text(d)} in {r.decay_grains} grains"
                lines.append(
                    f"{law}; the {r.decay_grains}-grain map: {mapped.text(d)}"
                    + self._difference(mapped, r.decay[tol])
                )
            lines.append(f"  {r.decay_wall_s:.1f} s for the conservative and the linear run.")
        elif r.decay_note:
            lines.append(f"  Table I's law not run directly: {r.decay_note}.")
        return lines

    @staticmethod
    def _difference(mapped, direct):
        """ ", difference +0.9 (within its uncertainty)" of a direct run's depth from a map's value."""
        if mapped.kind != "value" or not np.isfinite(direct):
            return ""
        diff = direct - mapped.value
        within = "within" if abs(diff) <= mapped.uncertainty + 1e-9 * abs(mapped.value) else "outside"
        return f", difference {diff:+.3g} ({within} its uncertainty)"

    def markdown(self) -> str:
        """The answer as a short markdown file: the summary, and a table of the numbers."""
        d = self.inputs["diameter"]
        rows = [
            ("epsilon = V T/Delta_1", f"{self.epsilon:.4g}"),
            ("tau = A/T" if self.law == MAP_LAW else "gamma (dashpot)", f"{self.tau:.4g}"),
        ]
        for tol in DECAY_TOLERANCES:
            rows.append(
                (
                    f"Table I's law within {100 * tol:g} % below depth (validity map)",
                    self.decay.get(tol, Depth("outside")).text(d),
                )
            )
        rows.append((f"losses > {100 * self.tolerance:g} % beyond depth (loss map)", self.loss.text(d)))
        if self.direct is not None:
            r = self.direct
            rows.append(
                (
                    f"losses > {100 * self.tolerance:g} % beyond depth (direct, N = {r.loss_grains})",
                    direct_depth(r.loss.get(self.tolerance, np.nan), r.loss_deepest).text(d),
                )
            )
            for tol in sorted(r.decay):
                rows.append(
                    (
                        f"Table I's law within {100 * tol:g} % below depth (direct, N = {r.decay_grains})",
                        direct_depth(r.decay[tol], r.decay_deepest, miss=r.decay_tail).text(d),
                    )
                )
        table = "\n".join(f"| {k} | {v} |" for k, v in rows)
        summary = "\n".join(
            f"- {line}" if not line.startswith("  ") else f"  - {line.strip()}"
            for line in self.summary().splitlines()
        )
        return (
            "# One bead's answer\n\n"
            f"{summary}\n\n| quantity | value |\n|---|---|\n{table}\n\n"
            "Depths in grains below the top (metres in brackets). The loss depth's ± adds in quadrature "
            f"{INTERP_SAFETY:g} times the quadratic-minus-linear interpolation along each axis and the "
            f"map's resolution (max(1, {RESOLUTION_GRAINS:g}/tolerance) grains, at the point and at each "
            "corner); the decay depth's, the interpolation's and its jitter between the map's epsilons "
            "(docs/beads.md).\n"
        )

    def record(self) -> dict:
        """One row of numbers for a CSV: the inputs, epsilon, tau, the depths and bounds."""
        row = {
            **self.inputs,
            "law": self.law,
            "epsilon": self.epsilon,
            "tau": self.tau,
            "time_s": self.time,
            "overlap_m": self.overlap,
            "velocity_m_s": self.velocity,
        }
        for tol in DECAY_TOLERANCES:
            depth = self.decay.get(tol, Depth("outside"))
            row[f"decay_depth_{tol:g}"] = (
                depth.value if depth.kind == "value" else (np.inf if depth.kind == "beyond" else np.nan)
            )
            row[f"decay_uncertainty_{tol:g}"] = depth.uncertainty
        loss = self.loss
        row.update(
            loss_tolerance=self.tolerance,
            loss_kind=loss.kind,
            loss_depth=loss.value,
            loss_uncertainty=loss.uncertainty,
            loss_low=loss.low,
            loss_high=loss.high,
            loss_deepest=loss.deepest,
        )
        if self.direct is not None:
            r = self.direct
            row["direct_loss_depth"] = r.loss.get(self.tolerance, np.nan)
            row["direct_loss_grains"] = r.loss_grains
            row["direct_loss_wall_s"] = r.loss_wall_s
            for tol in DECAY_TOLERANCES:
                row[f"direct_decay_depth_{tol:g}"] = r.decay.get(tol, np.nan)
            row["direct_decay_grains"] = r.decay_grains
            row["direct_decay_wall_s"] = r.decay_wall_s
        return row
