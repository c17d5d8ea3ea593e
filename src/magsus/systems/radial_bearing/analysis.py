"""The standard analysis of a radial bearing or reluctance actuator (Meeker 1996 ch. 3, 5, 6,
8.1): force matrices M_j, realizability verdicts (Prop 5.3, Theorems 5.1, 5.2, 6.1), a
bias-linearization W (numerical, and analytic for symmetric even-pole bearings) and the
inductance, for one failure map.

A W is reported only when it satisfies eq. 6.11 to :data:`W_RESIDUAL_TOL` (:func:`judge_W`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.actuators.circuit import ReluctanceActuator
from magsus.actuators.quadratic import QuadraticActuator, failed_coil_matrix, row_space
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import BiasLinearization, bias_residual, find_W, rescale_bias
from magsus.inverse.bias_analytic import analytic_W, is_symmetric_bearing, opposed_pole_P
from magsus.inverse.realizability import RealizabilityReport, assess
from magsus.results import Serializable, plain
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.operating_point import OperatingPoint, operating_point

W_RESIDUAL_TOL = 1e-6
"""Largest max|W'M_jW - M_hat_j| (eq. 6.11) of a W that counts as a bias linearization. The
residual is relative to the force scale: the entries of M_hat_j are 1/2 whatever the units of
M_j (a W linearizing M_j scales as |M_j|^-1/2), so round-off leaves ~1e-15."""

UNIT_SCALE = (1e-3, 1e6)
"""Range of max|M_j| in which the Newton searches (unit-size random starts, absolute
tolerances, eqs. 6.19-6.24) are known to work; outside it "no W found" may be a scale effect."""


def judge_W(d: dict) -> dict:
    """Discard a W (numerical or analytic) that does not satisfy eq. 6.11 to
    :data:`W_RESIDUAL_TOL` and say so in the notes; note when the force scale is far from the
    one the searches assume. Returns the updated copy of a BearingAnalysis.to_dict()."""
    d = dict(d, notes=list(d.get("notes", [])))
    for key, res_key, what in (
        ("W", "W_residual", "the Newton W (eqs. 6.19-6.24)"),
        ("W_analytic", "W_analytic_residual", "the analytic W (Theorem 6.2)"),
    ):
        r = d.get(res_key)
        if d.get(key) is not None and not (
            r is not None and np.isfinite(r) and r <= W_RESIDUAL_TOL
        ):
            d["notes"].append(
                f"{what} misses eq. 6.11 by max|W'M_jW - M_hat_j| = {r:.3g} "
                f"(M_hat entries are 1/2; at most {W_RESIDUAL_TOL:g} is "
                "accepted): it is not a bias linearization and was discarded"
            )
            d[key] = None
            d[res_key] = None
            if key == "W":
                d["W_method"] = None
    scale = float(np.max(np.abs(np.asarray(d["M"], dtype=float)))) if d.get("M") else 0.0
    lo, hi = UNIT_SCALE
    if d.get("W") is None and not lo <= scale <= hi:
        unit = str(d.get("M_unit", ""))
        unit = "(non-dimensional)" if unit.startswith("1") else unit
        d["notes"].append(
            f"the force matrices are of order {scale:.3g} {unit}, "
            f"far from the unit scale the W search assumes ({lo:g} to {hi:g}: "
            "unit-size random starts, absolute tolerances): no W found may "
            "only reflect the scale; rescale the system (e.g. the "
            "non-dimensional form of App. A)"
        )
    return d


@dataclass(frozen=True, eq=False)
class BearingAnalysis(Serializable):
    """Everything ``magsus bearing`` shows for one actuator and failure map.

    JSON (``to_dict``, what ``magsus bearing --json`` prints): ``name`` as ``system``,
    ``failed``, ``inductance``, ``notes`` and the derived values below; ``W`` and
    ``W_analytic`` are the matrices, each discarded with a note when it misses eq. 6.11
    (:func:`judge_W`).

    Attributes
    ----------
    circuit : ReluctanceActuator
    actuator : QuadraticActuator       full (all coils) at the centred rotor
    failed : tuple of int              failed coils, 1-based
    K : ndarray (n, m)                 failed-coil and null-space reduction, i = K iota
    realizability : RealizabilityReport   for the reduced actuator
    W : BiasLinearization              numerical W (Newton), in full coil currents
    W_analytic : BiasLinearization or None   Theorem 6.2 with the P of eq. 8.1 (symmetric,
                                       even pole count)
    inductance : ndarray (n, n)        eq. 3.7, H (non-dimensional for mu0 = 1)
    """

    name: str
    circuit: ReluctanceActuator
    actuator: QuadraticActuator
    failed: tuple[int, ...]
    K: np.ndarray
    realizability: RealizabilityReport
    W: BiasLinearization | None
    W_analytic: BiasLinearization | None
    inductance: np.ndarray
    notes: tuple[str, ...] = field(default_factory=tuple)
    operating_point: OperatingPoint | None = None

    _json_exclude = (
        "circuit",
        "actuator",
        "K",
        "realizability",
        "W",
        "W_analytic",
        "operating_point",
    )
    _json_rename = {"name": "system"}
    _json_extra = (
        "units",
        "directions",
        "n_coils",
        "M",
        "M_unit",
        "realizable",
        "bias_vector",
        "W_residual",
        "W_method",
        "W_analytic_residual",
        "inductance_unit",
    )

    @property
    def units(self) -> str:
        return "non-dimensional (App. A)" if self.circuit.mu0 == 1.0 else "SI"

    @property
    def directions(self) -> list[str]:
        """Force directions of the actuator (e.g. ["x", "y"])."""
        return list(self.actuator.directions)

    @property
    def n_coils(self) -> int:
        return self.actuator.n

    @property
    def M(self) -> np.ndarray:
        """Force matrices M_j of the full actuator at the centred rotor (eq. 3.14)."""
        return self.actuator.M

    @property
    def M_unit(self) -> str:
        return self.actuator.unit

    @property
    def realizable(self) -> dict[str, Any]:
        """The realizability verdict, its reason, whether a bias linearization is possible
        and every condition (from :attr:`realizability`)."""
        rz = self.realizability.to_dict()
        return {
            "verdict": rz["verdict"],
            "reason": rz["reason"],
            "bias_linearization_possible": rz["bias_linearization_possible"],
            "conditions": rz["conditions"],
        }

    @property
    def bias_vector(self) -> np.ndarray | None:
        """The bias currents of Theorem 5.2 in full coil currents, when it holds."""
        t52 = next((v for v in self.realizability.verdicts if v.condition == "Theorem 5.2"), None)
        if t52 is not None and t52.holds:
            return self.K @ np.asarray(t52.evidence["i_o"])
        return None

    @property
    def W_residual(self) -> float | None:
        """max|W'M_jW - M_hat_j| (eq. 6.11) of the Newton W."""
        return None if self.W is None else bias_residual(self.W.W, self.actuator.M)

    @property
    def W_method(self) -> str | None:
        return None if self.W is None else self.W.method

    @property
    def W_analytic_residual(self) -> float | None:
        """max|W'M_jW - M_hat_j| (eq. 6.11) of the analytic W."""
        return (
            None if self.W_analytic is None else bias_residual(self.W_analytic.W, self.actuator.M)
        )

    @property
    def inductance_unit(self) -> str:
        return "mu0 N^2 a / g_o (non-dimensional)" if self.circuit.mu0 == 1.0 else "H"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready result; a W that misses eq. 6.11 is discarded with a note (judge_W)."""
        # "W" and "W_analytic" are the matrices of the BiasLinearization fields of the same
        # names, and judge_W may discard them
        out = super().to_dict()
        out["W"] = None if self.W is None else plain(self.W.W)
        out["W_analytic"] = None if self.W_analytic is None else plain(self.W_analytic.W)
        if self.operating_point is not None:  # only when one was asked for (new key)
            out["operating_point"] = self.operating_point.to_dict()
        return judge_W(out)

    def summary(self) -> str:
        """A few lines for a person: realizability, the W found, the operating point."""
        d = self.to_dict()
        lines = [
            f"{self.name}: {self.n_coils} coils, directions {', '.join(self.directions)}, "
            f"{self.units}" + (f", failed coils {list(self.failed)}" if self.failed else ""),
            f"all forces realizable: {'yes' if d['realizable']['verdict'] else 'no'}"
            f" ({d['realizable']['reason']})",
        ]
        if d["W"] is not None:
            lines.append(f"bias linearization W ({d['W_method']}): residual {d['W_residual']:.2e}")
        op = self.operating_point
        if op is not None:
            lines.append(op.summary())
        lines += [f"note: {n}" for n in d["notes"]]
        return "\n".join(lines)

    def to_ross(self, n: int, controller, **kw):
        """A ROSS bearing element at shaft node ``n`` (:func:`magsus.interop.ross.to_ross`)."""
        from magsus.interop.ross import to_ross

        return to_ross(self, n, controller, **kw)

    def to_statespace(self, mass: float):
        """The rigid mass ``m x'' = K_x x + K_i u`` at the operating point
        (:meth:`OperatingPoint.to_statespace`)."""
        if self.operating_point is None:
            raise ConfigError(
                "no operating point: give [operating_point] in the bearing file "
                "(bias and wiring) or pass bias_currents / bias_flux to "
                "analyze",
                param="operating_point",
            )
        return self.operating_point.to_statespace(mass)


def check_failed_coils(text: str | Sequence[int] | None, n: int) -> tuple[int, ...]:
    """1-based failed-coil numbers from "1,3" (or a sequence), checked against n coils and
    sorted (:func:`magsus.inverse.failure_maps.parse_failed` gives the map of active coils)."""
    if text is None or text == "":
        return ()
    if isinstance(text, str):
        try:
            vals = [int(t) for t in text.replace(" ", "").split(",") if t]
        except ValueError:
            raise ConfigError(
                f"--failed expects comma-separated coil numbers, got {text!r}"
            ) from None
    else:
        vals = [int(v) for v in text]
    bad = [v for v in vals if not 1 <= v <= n]
    if bad:
        raise ConfigError(f"failed coil numbers must be in 1..{n}; got {', '.join(map(str, bad))}")
    return tuple(sorted(set(vals)))


def analyze_bearing(
    bearing: RadialBearing | str,
    failed: Sequence[int] = (),
    starts: int = 40,
    seed: int = 0,
    **operating: Any,
) -> BearingAnalysis:
    """M matrices, realizability, a W and the inductance of a reluctance actuator.

    Parameters
    ----------
    bearing : RadialBearing or str
        The bearing, or a built-in name (``bearing-sym8`` or ``sym8``, ``asym6``, ``sym4``,
        ``3dof``) or a TOML path.
    failed : sequence of int
        Failed coils, 1-based.
    starts, seed :
        Random starts and seed of the Newton searches (Theorem 5.2 and W).
    **operating :
        Keywords of :func:`~magsus.systems.radial_bearing.operating_point.operating_point`
        (``bias_currents``, ``bias_flux``, ``bias_pattern``, ``wiring``, ``b_sat``,
        ``coil_resistance``); the operating point is computed when they are given or the file
        has an ``[operating_point]`` table.

    Raises
    ------
    InfeasibleError
        The remaining coils cannot produce all forces (names the failing condition), or no
        W was found although Theorem 6.1 holds.
    """
    if not isinstance(bearing, RadialBearing):
        bearing = RadialBearing.load(bearing)
    circ, model, name = bearing.circuit, bearing.config, bearing.name
    act = circ.actuator()
    failed = check_failed_coils(list(failed), circ.n)
    K1 = failed_coil_matrix(circ.n, [f - 1 for f in failed])
    red = act.reduce(K1)
    # remove the common null space (e.g. (1, ..., 1) with a coil on every pole), which makes
    # no force and only costs power (section 3, eq. 3.24)
    K2 = row_space(red.M.reshape(-1, red.n), 1e-10)
    K = K1 @ K2
    red2 = act.reduce(K)
    rz = assess(red2.M, starts=starts, rng=seed)
    notes: list[str] = []
    if not rz.realizable:
        what = f"with coil(s) {', '.join(map(str, failed))} failed, " if failed else ""
        raise InfeasibleError(
            f"{(model and model.name) or name}: {what}the actuator cannot produce all "
            f"forces with a finite slew rate: {rz.reason()}"
        )
    W = None
    try:
        Wr = find_W(red2.M, starts=starts, rng=seed)
        Wf = K @ Wr.W
        Wf = rescale_bias(Wf, 1.0 / np.linalg.norm(Wf[:, 0]))
        W = BiasLinearization(
            Wf,
            bias_residual(Wf, act.M),
            Wr.method,
            Wr.iterations,
            Wr.converged,
            Wr.message + "; bias column scaled to unit norm",
        )
    except InfeasibleError as exc:
        t61 = next(v for v in rz.verdicts if v.condition == "Theorem 6.1")
        notes.append(
            f"no bias linearization: {exc}"
            + ("" if t61.holds is not False else f" (Theorem 6.1 fails: {t61.reason})")
        )
    Wa = None
    if (
        circ.k == 2
        and circ.n % 2 == 0
        and is_symmetric_bearing(circ.angles_deg, circ.area, circ.turns, circ.gap)
    ):
        try:
            Wa = analytic_W(act.M, opposed_pole_P(circ.n), failed=[f - 1 for f in failed])
        except InfeasibleError as exc:
            notes.append(f"analytic W (eq. 8.1 P): {exc}")
    op = None
    if operating or (model is not None and model.operating_point is not None):
        if failed:
            notes.append("the operating point is that of the intact bearing (all coils on)")
        op = operating_point(bearing, **operating)
    return BearingAnalysis(
        (model and model.name) or name,
        circ,
        act,
        failed,
        K,
        rz,
        W,
        Wa,
        circ.inductance(),
        tuple(notes),
        op,
    )
