"""Study: open-loop characteristics of the planar-array Large-Gap Magnetic Suspension System
(Groom & Britcher 1992, NASA TP-3229) for the 5-, 6-, 7- and 8-coil arrays.

For each configuration and each source of per-coil coefficients (the printed OPERA tables,
or the coil field engine from the geometry) it computes the equilibrium currents, the
minimum-infinity-norm alternative, the uncontrolled fields, the modes of the linearized
model, controllability/observability, the B_x-null problem and the yaw sweep, and sets the
numbers beside the published ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import FIELD_NAMES, load_lgmss

REPORT_ORDER = 10
REPORT_TITLE = "Planar-array suspension (NASA TP-3229)"

CONFIGS = {5: "lgmss-5coil", 6: "lgmss-6coil", 7: "lgmss-7coil", 8: "lgmss-8coil"}

# Published results of TP-3229 (the tests hold an independent transcription in
# tests/reference/lgmss_published.py and check that both agree).
PUBLISHED = {
    "currents": {  # I_o/I_max, eqs 59, 60, 62, 64
        5: ("eq 59", [-0.7751, -0.2398, 0.6274, 0.6274, -0.2398]),
        6: ("eq 60", [-0.7973, -0.3947, 0.3947, 0.7973, 0.3947, -0.3947]),
        7: ("eq 62", [-0.8688, -0.5365, 0.1897, 0.7812, 0.7812, 0.1897, -0.5365]),
        8: ("eq 64", [-0.9753, -0.6843, 0.0, 0.6843, 0.9753, 0.6843, 0.0, -0.6843]),
    },
    "bx_null": {  # eqs 61, 63, 65
        6: ("eq 61", [-239.9959, 241.1959, -241.1959, 239.9959, -241.1959, 241.1959]),
        7: ("eq 63", [-132.6562, 119.2667, -82.8908, 29.9521, 29.9521, -82.8908, 119.2667]),
        8: ("eq 65", [-204.016, 144.012, 0.0, -144.012, 204.016, -144.012, 0.0, 144.012]),
    },
    "uncontrolled": {  # Tables 2, 5, 7, 9 (legible rows; signs restored)
        5: ("Table 2", {"Bx": -0.0419, "Bxxx": 0.1842, "Bxyy": 0.0615, "Bxzz": -0.2473}),
        6: ("Table 5", {"Bx": -0.0478, "Bxxx": 0.1498, "Bxyy": 0.0503, "Bxzz": -0.2001}),
        7: ("Table 7", {"Bx": -0.0514, "Bxxx": 0.1305, "Bxyy": 0.0438, "Bxzz": -0.1728}),
        8: ("Table 9", {"Bx": -0.0560, "Bxxx": 0.1083, "Bxyy": 0.0365, "Bxzz": -0.1425}),
    },
    "modes": {  # (n coils, case, [(label, |eigenvalue| rad/s, real or imaginary)])
        "table1": (5, "bxz_only", [("tumbling", 7.7995, "real"), ("rocking", 7.7995, "imag")]),
        "table3": (5, "bxz_bx", [("compass-needle (pitch)", 13.596, "real"),
                                 ("rocking", 4.474, "imag"),    # printed "1.474i"
                                 ("compass-needle (yaw)", 12.839, "real")]),
        "table4": (5, "full", [("compass-needle (pitch)", 13.669, "real"),
                               ("rocking", 1.794, "imag"),
                               ("compass-needle (yaw)", 12.839, "real"),
                               ("vertical oscillation (z)", 5.025, "imag"),  # printed "5.05i"
                               ("translational divergence (y)", 2.505, "real")]),
        "table6": (6, "full", [("compass-needle (pitch)", 14.402, "real"),
                               ("rocking", 1.993, "imag"),
                               ("compass-needle (yaw)", 13.717, "real"),
                               ("vertical oscillation (z)", 4.520, "imag"),
                               ("translational divergence (y)", 2.267, "real")]),
        "table8": (7, "full", [("compass-needle (pitch)", 14.834, "real"),
                               ("rocking", 2.139, "imag"),
                               ("compass-needle (yaw)", 14.218, "real"),
                               ("vertical oscillation (z)", 4.201, "imag"),
                               ("translational divergence (y)", 2.116, "real")]),
        "table10": (8, "full", [("compass-needle (pitch)", 15.384, "real"),
                                ("rocking", 2.311, "imag"),
                                ("compass-needle (yaw)", 14.841, "real"),
                                ("vertical oscillation (z)", 3.814, "imag"),
                                ("translational divergence (y)", 1.930, "real")]),
    },
    # printed eigenvector components of the '+' member of each pair (others print 0),
    # in the order of "modes"; unreadable entries (Table 4 mode 2 V_x "0.4.75", mode 5
    # Omega_z "0.0.75") are marked None and not compared
    "eigenvectors": {
        "table1": [{"Omega_y": 1.0, "theta_y": 0.128, "V_x": -0.161, "x": -0.021},
                   {"Omega_y": 1.0, "theta_y": -0.128j, "V_x": 0.161, "x": -0.021j}],
        "table3": [{"Omega_y": 1.0, "theta_y": 0.074, "V_x": -0.053, "x": -0.004},
                   {"Omega_y": 1.0, "theta_y": -0.223j, "V_x": 0.490, "x": -0.109j},
                   {"Omega_z": 1.0, "theta_z": 0.078}],
        "table4": [{"Omega_y": 1.0, "theta_y": 0.073, "V_x": -0.058, "x": -0.004},
                   {"Omega_y": 1.0, "theta_y": -0.557j, "V_x": None, "V_z": 0.001,
                    "x": -0.248j},
                   {"Omega_z": 1.0, "theta_z": 0.078},
                   {"Omega_y": -0.003, "theta_y": 0.001j, "V_x": -0.001, "V_z": 1.0,
                    "z": -0.199j},
                   {"Omega_z": None, "theta_z": 0.002, "V_y": 1.0, "y": 0.399}],
        "table6": [{"Omega_y": 1.0, "theta_y": 0.069, "V_x": -0.051, "x": -0.004},
                   {"Omega_y": 1.0, "theta_y": -0.502j, "V_x": 0.509, "x": -0.255j},
                   {"Omega_z": 1.0, "theta_z": 0.073},
                   {"V_z": 1.0, "z": -0.221j},
                   {"V_y": 1.0, "y": 0.441}],
        "table8": [{"Omega_y": 1.0, "theta_y": 0.067, "V_x": -0.047, "x": -0.003},
                   {"Omega_y": 1.0, "theta_y": -0.468j, "V_x": 0.548, "V_z": -0.001,
                    "x": -0.256j},
                   {"Omega_z": 1.0, "theta_z": 0.070},
                   {"Omega_y": 0.002, "V_x": 0.001, "V_z": 1.0, "z": -0.238j},
                   {"Omega_z": 0.003, "theta_z": 0.001, "V_y": 1.0, "y": 0.473}],
        "table10": [{"Omega_y": 1.0, "theta_y": 0.065, "V_x": -0.043, "x": -0.003},
                    {"Omega_y": 1.0, "theta_y": -0.433j, "V_x": 0.598, "x": -0.259j},
                    {"Omega_z": 1.0, "theta_z": 0.067},
                    {"V_z": 1.0, "z": -0.262j},
                    {"V_y": 1.0, "y": 0.518}],
    },
}

REPAIR_NOTES = (
    "Reading the text: the extraction dropped the minus signs of coils 2..N in Tables "
    "A2-A5 (an entry printed without its leading '0', e.g. '0269', is -0.0269); Bz and Bzz "
    "are printed once with down-arrows (same for all coils); A2(b) coil 2 Bxz must be "
    "-0.0152; the A4(b) rows of coils 3 and 4 are merged (coil 4 restored from coil 5 by "
    "mirror symmetry); A5(b) coils 2 and 4 Bxx '0003' are +0.0003 and coil 8 Bxz '´0174' is "
    "-0.0174. Every table is checked for exact mirror symmetry (y -> -y) and against the "
    "rotation of coil 1's tensors (within 5e-4). Each repair is commented in "
    "magsus/data/lgmss-*.toml.",
    "Table 3's '1.474i' is 4.474i and Table 4's '5.05i' is 5.025i, as their own "
    "eigenvectors show (theta_y = Omega_y/lambda = -0.223i; z = V_z/lambda = -0.199i).",
    "The equilibrium uses Bxz = 0.096 T/m exactly (TP-3229 p. 10; eq 52 with g = 9.81 gives "
    "0.0961) and element (5,3) of eq 40 is -Bxz (eq 53).",
    "W1/W2 and eq 57 are missing from the text. Derived: W2 = diag(vM/Ic, vM/Ic, 1, 1, "
    "vM/mc, vM/mc, vM/mc, 1, 1, 1) (torque rows scaled by vM/Ic, force rows by vM/mc); eq 57 "
    "is eq 54 written in suspended-element axes at yaw theta_z, rows "
    "[-sin K_x + cos K_y; K_z] and the [KF] rows of eq 58.",
    "Away from zero yaw the linearized model needs four second-gradient components the "
    "tables do not print (B_(yy)y, B_(yy)z, B_(yz)z, B_(zz)z); for the printed tables they "
    "are completed from the two traces, coil 1 rotated to each azimuth, and B_(yy)z = "
    "-B_xz/R of an axisymmetric coil (exact for the geometry fields, where the completion "
    "reproduces the engine's full tensors to 1e-7 T/m^2).",
)


@lru_cache(maxsize=None)
def run_configuration(n: int, fields: str) -> su.SuspensionAnalysis:
    """The full analysis of the n-coil built-in system with the given coefficients."""
    return su.analyze(load_lgmss(CONFIGS[n]), fields)


def _plus_modes(modes):
    return [m for m in modes if m.eigenvalue.real > 1e-12 or
            (abs(m.eigenvalue.real) <= 1e-12 and m.eigenvalue.imag > 1e-12)]


def match_mode(modes, label: str, kind: str):
    """The '+' member of the pair with this label and kind ('real' or 'imag')."""
    cands = [m for m in _plus_modes(modes) if m.label == label and
             ((abs(m.eigenvalue.imag) > abs(m.eigenvalue.real)) == (kind == "imag"))]
    return cands[0] if cands else None


def _modes_of(res: su.SuspensionAnalysis, case: str):
    return {"full": res.modes, "bxz_only": res.modes_bxz_only, "bxz_bx": res.modes_bxz_bx}[case]


COEF_BIG = 0.005         # |v| >= COEF_BIG: compared relatively (5 %), else absolutely (1.5e-3)
ROUNDOFF = 1e-12         # |value| or |deviation| below this (T, T/m, T/m^2) is round-off: 0


def field_unit(name: str) -> str:
    """SI unit of a per-coil coefficient of Tables A2-A5 (at maximum current): B_i in T,
    B_ij in T/m, B_(ij)k in T/m^2."""
    return {2: "T", 3: "T/m", 4: "T/m^2"}[len(name)]


def _snap(v: float) -> float:
    """Round-off (|v| < ROUNDOFF, e.g. 2.5e-18 for a structural zero) shown as 0."""
    return 0.0 if abs(v) < ROUNDOFF else float(v)


def coefficient_comparison(pub: su.CoilCoefficients, geo: su.CoilCoefficients):
    """Per field name: unit, coil-1 values, ratio and worst deviation over all coils.

    Tolerance (issue 2): 5 % for entries of magnitude >= 0.005, 1.5e-3 absolute below.
    A worst deviation is None where no entry falls in its class (e.g. no |v| >= 0.005);
    round-off (below ``ROUNDOFF``, structural zeros) is shown as 0. Returns rows and the
    list of ratios ours/OPERA of every entry >= 0.005 (only those enter the ratio range;
    ratios of smaller entries, e.g. 8-coil Bzz 0.886, are not meaningful at 4 decimals).
    """
    rows, ratios, all_ok = [], [], True
    for k in FIELD_NAMES:
        p, g = pub[k], geo[k]
        big = np.abs(p) >= COEF_BIG
        rel = np.abs(g[big] / p[big] - 1.0) if np.any(big) else None
        small = np.abs(g[~big] - p[~big]) if np.any(~big) else None
        same_sign = bool(np.all(np.sign(g[big]) == np.sign(p[big])))
        ok = bool((rel is None or np.max(rel) <= 0.05)
                  and (small is None or np.max(small) <= 1.5e-3) and same_sign)
        all_ok &= ok
        ratios.extend((g[big] / p[big]).tolist())
        rows.append((k, field_unit(k), _snap(p[0]), _snap(g[0]),
                     float(g[0] / p[0]) if p[0] != 0 else None,
                     None if rel is None else 100.0 * float(np.max(rel)),
                     None if small is None else _snap(float(np.max(small))), ok))
    return rows, ratios, all_ok


COEFFICIENT_HEADER = ("field", "unit (per coil at I_max)", "coil 1 OPERA", "coil 1 ours",
                      "ratio ours/OPERA", "worst |rel dev| over coils (|v|>=0.005), %",
                      "worst |abs dev| (|v|<0.005)", "within 5 % / 1.5e-3, same sign")


def _small_range(small: list[tuple[float, str]]) -> str:
    """"lo (where) to hi (where)" of the ratios of the small entries."""
    if not small:
        return "(none)"
    lo, hi = min(small), max(small)
    return f"{lo[0]:.3f} ({lo[1]}) to {hi[0]:.3f} ({hi[1]})"


def _fmt_vec(v) -> str:
    return "[" + ", ".join(f"{x:+.4f}" for x in v) + "]"


# ------------------------------------------------------------------ figures
def _mode_shape_figure(res: su.SuspensionAnalysis, path: Path) -> str:
    """Figure 2 style: the core displaced by each mode's position components."""
    from magsus.plotting import new_figure, save

    plus = _plus_modes(res.modes)
    fig, axes = new_figure(1, len(plus), size=(3.0 * len(plus), 3.2))
    axes = np.atleast_1d(axes)
    half_l, half_d = 0.3048 / 2, 0.1016 / 2
    for ax, m in zip(axes, plus):
        pos = m.vector[list(su.POSITION_STATES)]          # theta_y, theta_z, x, y, z
        k = int(np.argmax(np.abs(pos)))
        p = (pos * np.conj(pos[k]) / abs(pos[k])).real       # remove the phase
        ang_scale = math.radians(20.0) / max(abs(p[0]), abs(p[1]), 1e-12)
        lin_scale = 0.12 / max(np.max(np.abs(p[2:])), 1e-12)
        scale = min(ang_scale, lin_scale)
        th_y, th_z, x, y, z = p * scale
        side = m.group in ("pitch-x", "z")
        ax.set_aspect("equal")
        # equilibrium core (grey) and displaced core (colour)
        box = np.array([[-half_l, -half_d], [half_l, -half_d], [half_l, half_d],
                        [-half_l, half_d], [-half_l, -half_d]])
        ax.plot(box[:, 0], box[:, 1], color="0.7", lw=1)
        if side:   # x-z view; pitch theta_y about +y turns +x toward -z
            c, s = math.cos(th_y), math.sin(th_y)
            pts = np.array([[c * u + s * w, -s * u + c * w] for u, w in box]) + [x, z]
            ax.set_xlabel("x")
            ax.set_ylabel("z")
        else:      # x-y view; yaw theta_z about +z
            c, s = math.cos(th_z), math.sin(th_z)
            pts = np.array([[c * u - s * w, s * u + c * w] for u, w in box]) + [x, y]
            ax.set_xlabel("x")
            ax.set_ylabel("y")
        ax.fill(pts[:, 0], pts[:, 1], alpha=0.35, color="C0")
        ax.plot(pts[:, 0], pts[:, 1], color="C0")
        ax.annotate("", xy=(pts[1] + pts[2]) / 2, xytext=(pts[0] + pts[3]) / 2,
                    arrowprops=dict(arrowstyle="->", color="C3"))
        ax.set_xlim(-0.35, 0.35)
        ax.set_ylim(-0.25, 0.25)
        lam = m.eigenvalue
        lam_s = (f"±{abs(lam.imag):.3f}i" if abs(lam.imag) > abs(lam.real)
                 else f"±{abs(lam.real):.3f}")
        extra = ""
        if m.group == "pitch-x" and abs(pos[0]) > 1e-12:      # x / theta_y of the mode
            extra = f", x/theta_y = {abs(pos[2] / pos[0]):.3f} m/rad"
        ax.set_title(f"{m.label}\n{lam_s} rad/s{extra}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{res.n_coils}-coil configuration: open-loop mode shapes, amplitude "
                 "arbitrary (grey: equilibrium; arrow: magnetization, +x)", fontsize=10)
    return save(fig, path)


def _yaw_figure(n: int, sweeps: dict, path: Path) -> str:
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(6.4, 4.4))
    for fields, ys in sweeps.items():
        deg = np.degrees(ys.yaw)
        for c in range(ys.currents.shape[1]):
            ax.plot(deg, ys.currents[:, c], ls="-" if fields == "published" else "--",
                    color=f"C{c}", lw=1.2 if fields == "published" else 0.9,
                    label=f"coil {c + 1}" if fields == "published" else None)
    ax.set_xlabel("yaw angle theta_z, deg")
    ax.set_ylabel("I / I_max")
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=n, loc="upper center", bbox_to_anchor=(0.5, -0.14),
              handlelength=1.2, columnspacing=0.8)
    ax.set_title(f"{n}-coil configuration: equilibrium currents versus yaw\n"
                 "(solid: printed tables, dashed: geometry)", fontsize=9)
    return save(fig, path)


def yaw_system_matrices(coeffs: su.CoilCoefficients, core: su.CoreParameters,
                        psi: np.ndarray, bxz: float | None = None) -> np.ndarray:
    """A (eq 40) at each yaw theta_z (rad), shape (M, 10, 10), built exactly as
    :func:`magsus.systems.planar_array.yaw_sweep` builds it (equilibrium currents of eq 57, field
    totals rotated to suspended-element axes); its eigenvalues are ``yaw_sweep``'s."""
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    bxz = su.resolve_bxz(core, bxz).value
    cur = su.solve_currents(su.control_matrix(coeffs, psi), su.required_fields(bxz))
    r = su.rotation_z(psi)
    b = np.einsum("ma,mai->mi", cur @ coeffs.B, r)
    g = np.einsum("mab,mai,mbj->mij", np.einsum("mn,nab->mab", cur, coeffs.G), r, r)
    t = np.einsum("mn,nabc->mabc", cur, coeffs.T)
    t = np.einsum("mabc,mai,mbj,mck->mijk", t, r, r, r)
    index = {"Bx": (0,), "By": (1,), "Bz": (2,), "Bxx": (0, 0), "Bxy": (0, 1),
             "Bxz": (0, 2), "Byy": (1, 1), "Byz": (1, 2), "Bzz": (2, 2),
             "Bxxx": (0, 0, 0), "Bxyx": (0, 1, 0), "Bxzx": (0, 2, 0), "Bxyy": (0, 1, 1),
             "Bxyz": (0, 1, 2), "Bxzz": (0, 2, 2), "Bxxy": (0, 0, 1), "Bxxz": (0, 0, 2),
             "Bxzy": (0, 2, 1)}
    f = {name: (b, g, t)[len(ix) - 1][(slice(None),) + ix] for name, ix in index.items()}
    return su.batched_system_matrix(f, core)


@dataclass(frozen=True)
class TrackedYawModes:
    """The five '+' eigenvalues of A versus yaw, followed by continuity.

    Attributes
    ----------
    yaw : ndarray (M,)
        theta_z, rad.
    eigenvalues : ndarray (M, 5) complex
        rad/s; column j is one mode followed from yaw 0 (not a rank by magnitude).
    labels : tuple of str
        :func:`magsus.systems.planar_array.label_mode` name of each column at yaw 0.
    label_changes : tuple of int
        Number of yaw steps at which the column's own label differs from ``labels[j]``.
    """

    yaw: np.ndarray
    eigenvalues: np.ndarray
    labels: tuple[str, ...]
    label_changes: tuple[int, ...]

    def spread(self) -> np.ndarray:
        """(max - min) / mean of |eigenvalue| along each tracked mode."""
        mag = np.abs(self.eigenvalues)
        return (mag.max(0) - mag.min(0)) / mag.mean(0)

    def to_dict(self) -> dict:
        return {"yaw_deg": np.degrees(self.yaw).tolist(), "labels": list(self.labels),
                "eigenvalue_real": self.eigenvalues.real.tolist(),
                "eigenvalue_imag": self.eigenvalues.imag.tolist(),
                "label_changes": list(self.label_changes),
                "spread": self.spread().tolist()}


def track_yaw_modes(coeffs: su.CoilCoefficients, core: su.CoreParameters,
                    psi: np.ndarray) -> TrackedYawModes:
    """Follow the open-loop modes along the yaw sweep by continuity (eqs 40, 55-58).

    At each yaw the '+' member of every eigenvalue pair of A is matched to the previous
    yaw's modes by an assignment (Hungarian) minimizing ``|d lambda| / |lambda| + 1 -
    |<v_prev, v>|`` (unit eigenvectors), so nearly equal magnitudes (7 coils: rocking
    2.139i and translational divergence 2.116) cannot swap as a sort by |lambda| can.
    Each mode is named at yaw 0 by :func:`magsus.systems.planar_array.label_mode`.
    """
    from scipy.optimize import linear_sum_assignment

    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    A = yaw_system_matrices(coeffs, core, psi)
    lam_all, vec_all, lab_all = [], [], []
    for a in A:
        plus = _plus_modes(su.eigenmodes(a, core))
        lam_all.append(np.array([m.eigenvalue for m in plus]))
        v = np.array([m.vector / np.linalg.norm(m.vector) for m in plus])
        vec_all.append(v)
        lab_all.append([m.label for m in plus])
    n = lam_all[0].size
    if any(x.size != n for x in lam_all):
        raise ValueError("the number of eigenvalue pairs changes along the yaw sweep")
    order = [np.arange(n)]
    for m in range(1, psi.size):
        prev = order[-1]
        lp, vp = lam_all[m - 1][prev], vec_all[m - 1][prev]
        cost = (np.abs(lp[:, None] - lam_all[m][None, :]) / np.abs(lp)[:, None]
                + 1.0 - np.abs(np.conj(vp) @ vec_all[m].T))
        rows, cols = linear_sum_assignment(cost)
        order.append(cols[np.argsort(rows)])
    lam = np.array([lam_all[m][o] for m, o in enumerate(order)])
    labels = tuple(lab_all[0])
    changes = tuple(int(sum(lab_all[m][order[m][j]] != labels[j] for m in range(psi.size)))
                    for j in range(n))
    return TrackedYawModes(psi, lam, labels, changes)


_MODE_COLOURS = {"compass-needle (pitch)": "C0", "compass-needle (yaw)": "C1",
                 "vertical oscillation (z)": "C2", "rocking": "C3",
                 "translational divergence (y)": "C4"}


def _yaw_modes_figure(tracked: dict, path: Path) -> str:
    """|eigenvalue| of each tracked mode versus yaw; solid: real (divergence), dashed:
    imaginary (oscillation)."""
    from matplotlib.lines import Line2D

    from magsus.plotting import new_figure, save

    fig, axes = new_figure(1, len(tracked), size=(3.2 * len(tracked), 3.9), sharey=True)
    seen = {}
    for ax, (n, tm) in zip(np.atleast_1d(axes), tracked.items()):
        deg = np.degrees(tm.yaw)
        for j, label in enumerate(tm.labels):
            lam = tm.eigenvalues[:, j]
            col = _MODE_COLOURS.get(label, f"C{5 + j}")
            imag = np.abs(lam.imag) > np.abs(lam.real)
            mag = np.abs(lam)
            ax.plot(deg, np.where(~imag, mag, np.nan), color=col, lw=1.3, ls="-")
            ax.plot(deg, np.where(imag, mag, np.nan), color=col, lw=1.3, ls="--")
            seen.setdefault(label, col)
        ax.set_title(f"{n} coils", fontsize=9)
        ax.set_xlabel("yaw theta_z, deg")
        ax.set_xticks(range(0, 361, 90))
        ax.set_xlim(0, 360)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("|eigenvalue|, rad/s")
    handles = [Line2D([], [], color=c, lw=1.5, label=lab) for lab, c in seen.items()]
    handles += [Line2D([], [], color="k", ls="-", label="real (divergence)"),
                Line2D([], [], color="k", ls="--", label="imaginary (oscillation)")]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle("Open-loop eigenvalues versus yaw (printed tables), modes followed by "
                 "continuity and named at yaw 0", fontsize=10)
    return save(fig, path)


# ------------------------------------------------------------------ report section
def report_section(figdir: Path, progress=None):
    """The planar-array suspension section of ``magsus report``."""
    from magsus.report.model import Comparison, Figure, Section, Table

    say = progress or (lambda msg: None)
    comps: list[Comparison] = []
    tables: list[Table] = []
    figures: list[Figure] = []
    data: dict = {"configurations": {}}
    summary_rows, bx_rows, inf_rows, yaw_rows = [], [], [], []
    ratios_all: list[float] = []
    small_all: list[tuple[float, str]] = []   # coil-1 ratios of entries below COEF_BIG
    coef_ok_all = True
    yaw_modes = {}
    psi = np.radians(np.arange(0.0, 360.0, 1.0))

    for n in CONFIGS:
        say(f"planar array: {n}-coil configuration")
        pub = run_configuration(n, "published")
        geo = run_configuration(n, "geometry")
        # --- equilibrium currents
        eqn, want = PUBLISHED["currents"][n]
        for c, (ours, w) in enumerate(zip(pub.equilibrium.currents, want)):
            comps.append(Comparison(f"{n} coils, {eqn}: coil {c + 1} equilibrium current",
                                    float(ours), w, "0.0002 abs",
                                    bool(abs(ours - w) <= 2e-4), "I/Imax"))
        # --- uncontrolled fields
        tab, vals = PUBLISHED["uncontrolled"][n]
        for k, w in vals.items():
            ours = pub.uncontrolled[k]
            unit = "T" if len(k) == 2 else ("T/m" if len(k) == 3 else "T/m^2")
            comps.append(Comparison(f"{n} coils, {tab}: uncontrolled {k}", ours, w,
                                    "1e-4 abs", bool(abs(ours - w) <= 1e-4), unit,
                                    "sign restored" if k in ("Bx", "Bxzz") else ""))
        # --- B_x null
        bxp, bxg = pub.bx_null, geo.bx_null
        if n in PUBLISHED["bx_null"]:
            eqb, wb = PUBLISHED["bx_null"][n]
            wmax = max(abs(v) for v in wb)
            comps.append(Comparison(
                f"{n} coils, {eqb}: largest B_x-null current (paper-style solution)",
                bxp.max_current, wmax, "1 %",
                bool(abs(bxp.max_current - wmax) <= 0.01 * wmax), "I/Imax",
                f"ill-conditioned (condition number {bxp.condition_number:.0f}); exceeds the "
                f"coil limit by a factor of {bxp.max_current:.0f}"))
            dev = float(np.max(np.abs(bxp.currents - np.array(wb))) / wmax)
            comps.append(Comparison(f"{n} coils, {eqb}: all B_x-null currents, max deviation",
                                    100 * dev, 0.0, "1 % of the largest", bool(dev <= 0.01),
                                    "%"))
        for label, r, bx in (("published", pub, bxp), ("geometry", geo, bxg)):
            bx_rows.append((f"{n} coils", label, bx.rank, bx.exact_rank,
                            float(bx.condition_number), float(bx.tolerance), bx.verdict,
                            None if bx.max_current is None else bx.max_current))
        # --- controllability / observability
        for label, r in (("published", pub), ("geometry", geo)):
            comps.append(Comparison(
                f"{n} coils ({label} fields): controllable from currents / observable from "
                "positions", f"{r.controllable} / {r.observable}", "True / True", "rank 10",
                bool(r.controllable and r.observable), "",
                f"ranks {r.controllability.rank}/{r.observability.rank}, singular-value "
                f"threshold {r.controllability.tol:.1e}/{r.observability.tol:.1e} "
                "(relative 1e-9, balanced states)"))
        # --- inf-norm
        inf = pub.equilibrium.inf_norm
        infg = geo.equilibrium.inf_norm
        inf_rows.append((f"{n} coils", inf.two_norm_max_current, inf.max_current,
                         100 * inf.reduction, infg.two_norm_max_current, infg.max_current,
                         100 * infg.reduction))
        summary_rows.append((f"{n} coils", _fmt_vec(pub.equilibrium.currents),
                             _fmt_vec(geo.equilibrium.currents),
                             _fmt_vec(pub.equilibrium.inf_norm.currents)))
        # --- coefficients
        rows, ratios, ok = coefficient_comparison(pub.coefficients, geo.coefficients)
        ratios_all.extend(ratios)
        coef_ok_all &= ok
        small_ratios = [f"{r[0]} {r[4]:.3f}" for r in rows
                        if r[4] is not None and abs(r[2]) < COEF_BIG]
        small_all.extend((r[4], f"{n}-coil {r[0]}") for r in rows
                         if r[4] is not None and abs(r[2]) < COEF_BIG)
        tables.append(Table(
            f"{n} coils: per-coil coefficients, geometry (field engine) vs OPERA "
            "(Tables A2-A5)", COEFFICIENT_HEADER, tuple(rows),
            note="Values per coil at maximum current (T, T/m, T/m^2). Entries with |v| >= "
                 "0.005 are compared relatively (5 %) and only their ratios enter the ratio "
                 "range of the summary comparison; smaller entries are compared absolutely "
                 "(1.5e-3), since 4 printed decimals make their ratios meaningless"
                 + (f" (coil 1 here: {', '.join(small_ratios)})" if small_ratios else "")
                 + ". '-': no entry in that class; deviations below 1e-12 (structural "
                 "zeros, round-off) are shown as 0."))
        # --- yaw sweep
        say(f"planar array: {n}-coil yaw sweep")
        sweeps = {}
        tracked = {}
        for label, r in (("published", pub), ("geometry", geo)):
            ys = su.yaw_sweep(r.coefficients, r.core, psi)
            sweeps[label] = ys
            tm = track_yaw_modes(r.coefficients, r.core, psi)
            tracked[label] = tm
            sp = tm.spread()
            j = int(np.argmax(sp))
            yaw_rows.append((f"{n} coils", label, float(np.max(np.abs(ys.current_sum))),
                             float(np.max(ys.sinusoid_residual / ys.amplitude)),
                             100 * float(sp[j]), tm.labels[j],
                             "none" if not any(tm.label_changes) else
                             ", ".join(f"{lab}: {c}" for lab, c in
                                       zip(tm.labels, tm.label_changes) if c)))
        yaw_modes[n] = tracked["published"]
        figures.append(Figure(_yaw_figure(n, sweeps, figdir / f"lgmss_{n}coil_yaw.png"),
                              f"{n}-coil configuration: equilibrium currents versus yaw "
                              f"(eq 57; cf. TP-3229 Figure {n - 2}). They sum to zero and "
                              "are sinusoidal."))
        figures.append(Figure(_mode_shape_figure(pub, figdir / f"lgmss_{n}coil_modes.png"),
                              f"{n}-coil configuration: open-loop mode shapes (cf. TP-3229 "
                              "Figure 2), from the eigenvectors of eq 40 with the printed "
                              "tables."))
        data["configurations"][CONFIGS[n]] = {
            "published": pub.to_dict(), "geometry": geo.to_dict(),
            "yaw": {k: {"current_sum_max": float(np.max(np.abs(v.current_sum))),
                        "sinusoid_residual": v.sinusoid_residual.tolist(),
                        "amplitude": v.amplitude.tolist(),
                        "mode_spread": dict(zip(tracked[k].labels,
                                                tracked[k].spread().tolist()))}
                    for k, v in sweeps.items()}}

    # --- modes (Tables 1, 3, 4, 6, 8, 10), printed tables and geometry
    say("planar array: modes")
    for table, (n, case, modes) in PUBLISHED["modes"].items():
        tname = "Table " + table[5:]
        for label, mag, kind in modes:
            for fields, tol in (("published", 1e-3), ("geometry", 2e-2)):
                res = run_configuration(n, fields)
                m = match_mode(_modes_of(res, case), label, kind)
                ours = None if m is None else float(abs(m.eigenvalue))
                note = "repaired from '1.474i'" if (table == "table3" and kind == "imag") else (
                    "repaired from '5.05i'" if (table == "table4" and mag == 5.025) else "")
                comps.append(Comparison(
                    f"{n} coils, {tname} ({fields} fields): {label} eigenvalue"
                    + (" (imaginary)" if kind == "imag" else " (real)"),
                    ours if ours is not None else "missing", mag,
                    f"{100 * tol:g} %", bool(ours is not None and abs(ours - mag) <= tol * mag),
                    "rad/s", note))
    for table, vecs in PUBLISHED["eigenvectors"].items():
        n, case, modes = PUBLISHED["modes"][table]
        res = run_configuration(n, "published")
        for (label, mag, kind), printed in zip(modes, vecs):
            m = match_mode(_modes_of(res, case), label, kind)
            devs = [abs(complex(v) - complex(printed.get(st, 0.0)))
                    for st, v in zip(su.STATE_NAMES, m.vector) if printed.get(st, 0) is not None]
            worst = float(max(devs))
            comps.append(Comparison(
                f"{n} coils, Table {table[5:]}: {label} eigenvector, largest deviation of "
                "the 10 components", worst, 0.0, "0.002 abs", bool(worst <= 2e-3), "",
                "normalized to largest component 1; garbled entries skipped"
                if any(v is None for v in printed.values()) else
                "normalized to largest component 1"))
    figures.append(Figure(_yaw_modes_figure(yaw_modes, figdir / "lgmss_yaw_modes.png"),
                          "Magnitudes of the five eigenvalue pairs versus yaw, printed tables, "
                          "each mode followed by continuity (solid: real, a divergence; "
                          "dashed: imaginary, an oscillation): 'the open-loop modes do not "
                          "change significantly as a function of yaw orientation'."))

    ratios_arr = np.array(ratios_all)
    above = 100 * (np.mean(ratios_arr) - 1)
    tables.insert(0, Table(
        "Equilibrium currents I/Imax (eq 54): printed tables, geometry, minimum inf-norm",
        ("configuration", "min 2-norm, printed tables", "min 2-norm, geometry",
         "min inf-norm (LP), printed tables"), tuple(summary_rows)))
    tables.insert(1, Table(
        "Minimum-infinity-norm currents (linear program; TP-3229 mentions, does not compute)",
        ("configuration", "largest |I|/Imax, 2-norm (tables)", "largest, inf-norm (tables)",
         "lower by, %", "largest, 2-norm (geometry)", "largest, inf-norm (geometry)",
         "lower by, %"), tuple(inf_rows),
        note="With 5 coils the solution is unique; with 6-8 coils the LP lowers the largest "
             "current. The paper avoided this solution because it can jump with orientation "
             "(ref. 5)."))
    tables.insert(2, Table(
        "B_x-null system [K; K_x] I = [0 0 0 0 Bxz 0] (eqs 61, 63, 65)",
        ("configuration", "fields", "rank at data precision", "rank at machine precision",
         "condition number", "singular-value threshold", "verdict",
         "largest |I|/Imax of the solution"), tuple(bx_rows),
        note="For identical, equally spaced coils K_x and K_xz are both proportional to "
             "cos(phi_n): the extended system has rank 5 and B_x cannot be set independently "
             "of B_xz. The printed tables are full rank only at machine precision: their "
             "smallest singular value is below the possible rounding error of the tables "
             "(half a unit of the 4th decimal, Frobenius norm), so the paper's huge currents "
             "come from rounding. With 5 coils there are 6 conditions and 5 currents."))
    tables.insert(3, Table(
        "Yaw sweep 0-360 deg (eqs 55-58), 1-degree steps",
        ("configuration", "fields", "max |sum I_n|", "max rms deviation from a sinusoid / "
         "amplitude", "max spread of |eigenvalue| along a mode, %", "mode with that spread",
         "yaw steps where a mode's own label changes"), tuple(yaw_rows),
        note="Spread = (max - min) / mean of |eigenvalue| over yaw, for each mode followed by "
             "continuity (eigenvalue and eigenvector matched from step to step, not ranked "
             "by magnitude); modes named at yaw 0 by the eigenvector rule of TP-3229 "
             "pp. 10-11."))
    comps.append(Comparison(
        "All per-coil coefficients of Tables A2-A5 from geometry: within 5 % (|v| >= 0.005) "
        "or 1.5e-3, same sign", str(coef_ok_all), "True", "5 % / 1.5e-3", coef_ok_all, "",
        f"ours are on average {above:+.1f} % relative to OPERA (ratio range "
        f"{ratios_arr.min():.3f}-{ratios_arr.max():.3f} over the {ratios_arr.size} entries "
        "with |v| >= 0.005; smaller entries are compared absolutely and excluded: their "
        "coil-1 ratios range " + _small_range(small_all) + ")"))
    ok = sum(1 for c in comps if c.ok)
    summary = (
        "A permanent-magnet core (Table A1) levitated 0.9144 m above planar arrays of 5-8 "
        "air-core electromagnets (Tables A2-A5). Equilibrium currents (eqs 50-54), "
        "uncontrolled fields (Tables 2, 5, 7, 9), the linearized model (eqs 40, 49), its "
        "modes (Tables 1, 3, 4, 6, 8, 10), controllability/observability, the B_x-null "
        "problem (eqs 61, 63, 65) and the yaw sweep (eqs 55-58) are computed from the printed "
        "coefficient tables and, independently, from the coil geometry with the magsus field "
        f"engine. {ok} of {len(comps)} comparisons are within tolerance. The field engine's "
        f"coefficients are on average {above:.1f} % above OPERA's, so its currents are about "
        "as much lower and its eigenvalues within 2 %. Every configuration is controllable "
        "from the coil currents and observable from the positions; the highest modes are the "
        "compass-needle modes caused by the uncontrolled B_x, and B_x cannot be controlled "
        "independently with these arrays (rank 5).")
    data["coefficient_ratio_mean"] = float(np.mean(ratios_arr))
    return Section(REPORT_TITLE, summary=summary, comparisons=tuple(comps),
                   tables=tuple(tables), figures=tuple(figures), notes=REPAIR_NOTES,
                   data=data)
