"""The single transcription of the published values (magsus.reference) against the seed text
it was read from: wherever a table, equation or sentence can be parsed from the plain-text
extraction, the reference holds exactly the printed numbers, and every repair is named (the
repaired value sits beside the printed one). Skipped when the seeds are not present.
"""

import re
from pathlib import Path

import numpy as np
import pytest

from magsus.reference import hebbale_taylor as ht
from magsus.reference import meeker1996 as mk
from magsus.reference import tp3229 as tp

ROOT = Path(__file__).resolve().parents[2]  # tests/project/ -> the repository
SEEDS = ROOT.parent / "shared" / "seeds"  # the reference documents beside it
TP3229 = "000_9f4b03777c321016.txt"
MEEKER = "002_4a8b24d5725b9ee4.txt"
HEBBALE = "003_778e4b9a4c121dea.txt"

NUM = re.compile(r"-?\d+(?:\.\d*)?")
DEC6 = re.compile(r"-?\d+\.\d{6}")


def seed_lines(name: str, start: int, end: int) -> list[str]:
    """Lines start..end (1-based, inclusive, as ``sed -n START,ENDp``) of a seed."""
    path = SEEDS / name
    if not path.exists():
        pytest.skip(f"seed {name} not available")
    return path.read_text(encoding="utf-8").split("\n")[start - 1 : end]


def _numbers(text: str) -> list[float]:
    return [float(v) for v in NUM.findall(text)]


# ------------------------------------------------------------------------- TP-3229
def test_tp3229_currents_eqs_59_to_65():
    """Eqs 59-65 (equilibrium and B_x-null currents) as printed, read from the display
    lines and their equation tags."""
    lines = seed_lines(TP3229, 380, 455)
    eqs = {}
    for k, line in enumerate(lines):
        if not (line.startswith("$$") and r"I_{\max}" in line):
            continue
        body = line.split("=", 1)[1]
        tag = re.search(r"\((\d\d)\)|\\tag\{(\d\d)\}", body)
        if tag:
            num, body = int(tag.group(1) or tag.group(2)), body[: tag.start()]
        else:
            num = int(re.fullmatch(r"\((\d\d)\)", lines[k + 1].strip()).group(1))
        eqs[num] = _numbers(body)
    assert eqs == {
        59: tp.EQ_59,
        60: tp.EQ_60,
        61: tp.EQ_61,
        62: tp.EQ_62,
        63: tp.EQ_63,
        64: tp.EQ_64,
        65: tp.EQ_65,
    }
    for n, cur in tp.EQUILIBRIUM_CURRENTS.items():
        assert len(cur) == n and cur == eqs[int(tp.EQUILIBRIUM_CURRENTS_SOURCE[n][3:])]
    for n, cur in tp.BX_NULL_CURRENTS.items():
        assert len(cur) == n and cur == eqs[int(tp.BX_NULL_SOURCE[n][3:])]


def test_tp3229_eigenvalues_tables_1_to_10():
    """The eigenvalues of Tables 1, 3, 4, 6, 8, 10 (magnitude, real or imaginary) as printed,
    except the two named repairs (Table 3 '1.474i' -> 4.474i, Table 4 '5.05i' -> 5.025i)."""
    lines = seed_lines(TP3229, 650, 845)
    printed = [re.findall(r"\+/-(\d+\.\d+)(i?) rad/sec", ln) for ln in lines if "rad/sec" in ln]
    assert len(printed) == len(tp.MODES)
    for (table, modes), row in zip(tp.MODES.items(), printed):
        assert len(row) == len(modes), table
        for k, ((lam, _, _), (mag, imag)) in enumerate(zip(modes, row)):
            assert (imag == "i") == (lam.imag != 0), (table, k)
            want = tp.EIGENVALUES_PRINTED.get((table, k), abs(lam))
            assert float(mag) == pytest.approx(want, abs=1e-12), (table, k)
    for (table, k), mag in tp.EIGENVALUES_PRINTED.items():
        assert abs(abs(tp.MODES[table][k][0]) - mag) > 1e-3  # a repair, not a copy


def test_tp3229_printed_scalars():
    """B_xz = 0.096 T/m (p. 10) and the legible Table A1 entries."""
    text = "\n".join(seed_lines(TP3229, 386, 386))
    assert float(re.search(r"found to be (\d\.\d+) T/m", text).group(1)) == tp.EQ_52_BXZ
    a1 = "\n".join(seed_lines(TP3229, 488, 498))
    assert (
        float(re.search(r"mass, .*?(\d+\.\d+)\s*$", a1, re.M).group(1)) == tp.TABLE_A1_CORE["mass"]
    )


# --------------------------------------------------------------------- Meeker 1996
def _latex_matrix(line: str) -> np.ndarray:
    body = line.split(r"\begin{bmatrix}", 1)[1].split(r"\end{bmatrix}", 1)[0]
    return np.array([_numbers(row) for row in body.split("\\\\")])


def test_meeker_eqs_3_24_8_8_8_9():
    """K of eq. 3.24, W of eq. 8.8 and the coefficients of eq. 8.9 as printed."""
    assert np.array_equal(_latex_matrix(seed_lines(MEEKER, 581, 581)[0]), mk.EQ_3_24_K)
    assert np.array_equal(_latex_matrix(seed_lines(MEEKER, 1834, 1834)[0]), mk.EQ_8_8_W)
    text = seed_lines(MEEKER, 1839, 1839)[0]
    rows = re.findall(
        r"&= ([-+]?\d\.\d+)\\hat\{i\}_\{o\} ([-+]\d\.\d+)f_\{x\}/\\hat\{i\}_\{o\} "
        r"([-+]\d\.\d+)f_\{y\}",
        text,
    )
    assert np.array_equal(np.array(rows, float), mk.EQ_8_9)


def test_meeker_tables_10_2_to_10_5():
    """Tables 10.2-10.5 as printed ('-' = no solution, row 1.6); the one repair is Table
    10.5 row 3.2 +Z, 2290 -> 290, and it is kept beside the printed row."""
    lines = seed_lines(MEEKER, 2480, 2570)
    pts = [
        re.findall(r"-?\d+\.\d+", ln.split("\t", 1)[1])
        for ln in lines
        if re.match(r"[1-6]\t\{", ln)
    ]
    pts = np.array(pts, float)
    assert np.array_equal(pts[:, :3], mk.TABLE_10_2_POINTS_CM)
    assert np.array_equal(pts[:, 3:], mk.TABLE_10_2_DIRECTIONS)
    rows = {}
    for ln in lines:
        f = ln.split("\t")
        if re.fullmatch(r"[123]\.[1-6]", f[0]):
            vals = [_numbers(x) for x in f[1:] if x.strip()]
            cur = None if not vals[0] else tuple(v[0] for v in vals[:6])
            rows[f[0]] = (cur, *(v[0] for v in vals[6 if cur else len(vals) - 1 :]))
    for table, prefix in ((mk.TABLE_10_3, "1."), (mk.TABLE_10_4, "2."), (mk.TABLE_10_5, "3.")):
        assert {k: v for k, v in rows.items() if k.startswith(prefix)} == table
    diff = {
        (k, j)
        for k in mk.TABLE_10_5
        for j in range(6)
        if mk.TABLE_10_5[k][0][j] != mk.TABLE_10_5_REPAIRED[k][0][j]
    }
    assert diff == {("3.2", 5)}
    assert mk.TABLE_10_5_REPAIRED["3.2"][0][5] == 290 and mk.TABLE_10_5["3.2"][0][5] == 2290


def test_meeker_appendix_a1_a25_b2():
    """App. A.1 (the 11 unique maps, relative load capacities, f_max, 93 maps), the sample
    run of findw.c (A.2.5: its W, as a multiset since the listing is scrambled, and the
    history) and App. B.2 (W, f_max, ring currents) as printed."""
    a1 = seed_lines(MEEKER, 2733, 2768)
    cases = tuple(m.group(1) for ln in a1 if (m := re.fullmatch(r"\d+\t([01]{8})", ln)))
    assert cases == mk.APP_A_1_CASES
    caps = tuple(float(m.group(1)) for ln in a1 if (m := re.fullmatch(r"\d+\t([\d.]+)%", ln)))
    assert caps == mk.APP_A_1_RELATIVE_LOAD_CAPACITY
    assert f"there are {mk.APP_A_1_N_MAPS_0_TO_3} different ways" in a1[2]
    assert f"f_{{max}} = {mk.APP_A_1_F_MAX_CASE1}" in seed_lines(MEEKER, 2784, 2784)[0]
    assert f"f}}_{{max}} = {mk.APP_A_1_F_MAX_CASE10}" in seed_lines(MEEKER, 2823, 2823)[0]
    history = tuple(
        float(v)
        for ln in seed_lines(MEEKER, 3660, 3681)
        for v in re.findall(r"max\}? = (0\.\d{6})", ln)
    )
    assert history == mk.APP_A_2_5_HISTORY and history[-1] == mk.APP_A_2_5_F_MAX
    listing = [float(v) for ln in seed_lines(MEEKER, 3684, 3707) for v in DEC6.findall(ln)]
    assert sorted(listing) == sorted(mk.APP_A_2_5_W.ravel().tolist())
    b2 = [[float(v) for v in DEC6.findall(ln)] for ln in seed_lines(MEEKER, 4154, 4161)]
    assert np.array_equal(np.array(b2), mk.APP_B_2_W)
    ring = seed_lines(MEEKER, 4152, 4152)[0]
    assert re.findall(r"i\}_\{max\} = (\d\.\d)", ring) == [
        str(mk.APP_B_2_RING_I_MAX_ALL),
        str(mk.APP_B_2_RING_I_MAX_WITHOUT_ONE_COIL),
    ]
    assert (
        f"f_{{max}} = {mk.APP_B_2_F_MAX}$ for a half back iron" in seed_lines(MEEKER, 4163, 4163)[0]
    )


def test_meeker_chapters_7_and_9_scalars():
    """Section 7.2 bias levels, section 9.2 saturation force, section 9.3.1 horseshoe."""
    assert (
        "c = " + ", ".join(f"{c:g}" for c in mk.SEC_7_2_BIAS_LEVELS) + "."
        in seed_lines(MEEKER, 1658, 1658)[0]
    )
    s92 = seed_lines(MEEKER, 2097, 2097)[0]
    assert (
        f"achieved at f = {mk.SEC_9_2_SATURATION_FORCE}, compared with "
        f"{mk.SEC_9_2_BIAS_LINEARIZATION_FORCE} for the bias linearization" in s92
    )
    assert f"= {mk.SEC_9_3_1_BIAS_CURRENT} \\,\\mathrm{{A}}" in seed_lines(MEEKER, 2151, 2151)[0]
    s931 = seed_lines(MEEKER, 2156, 2156)[0]
    assert f"About {mk.SEC_9_3_1_NEWTON_STEPS} steps" in s931
    assert f"b_1 = b_2 = {mk.SEC_9_3_1_B0}$, $h_1 = h_2 = {mk.SEC_9_3_1_H0}$" in s931
    assert f"f_{{max}} = {mk.SEC_9_3_1_F_MAX:g}$ N" in s931


# ------------------------------------------------------------------ Hebbale & Taylor
@pytest.mark.parametrize(
    "line, text",
    [
        (168, f"x_0 = {ht.SINGLE_X0}$"),
        (473, "K = [" + " \\ ".join(f"{g:.2f}" for g in ht.TABLE_1_GAINS) + "]"),
        (236, f"there are {ht.TWO_N_EQUILIBRIA} equilibrium points"),
        (
            236,
            f"$y \\sim {ht.TWO_OUTER_EQUILIBRIA[0] * 1e4:.1f} \\cdot 10^{{-4}}$ and "
            f"$y \\sim {ht.TWO_OUTER_EQUILIBRIA[1] * 1e4:.1f} \\cdot 10^{{-4}}$",
        ),
        (240, f"\\Omega = {ht.TWO_FOLD_RPM:.0f}$ rpm"),
        (246, f"\\Omega = {ht.TWO_HOPF_RPM:.0f}$ rpm"),
        (272, "3^2 equilibrium points" if ht.FOUR_N_EQUILIBRIA == 3**2 else "(9 != 3^2)"),
        (274, f"At about {ht.FOUR_COALESCENCE_RPM:,.0f} rpm points 3 and 9 coalesce"),
        (282, f"critical speed of {ht.FOUR_HOPF_RPM:.0f} rpm"),
        (284, "an unstable limit cycle"),
        (286, f"\\Omega = {ht.FOUR_TRANSIENT_RPM:.0f}$ rpm"),
        (286, "Two converge to the equilibrium point and one diverges"),
        (294, f"loss of lift is about {100 * ht.LIFT_LOSS_12500:.0f}% at 12500 rpm"),
        (429, f"approximately {100 * ht.HARMONIC_STEP_CHANGE:.0f}% change in the lift force"),
        (429, f"{ht.DEFAULT_HARMONICS} terms were used in all the calculations"),
    ],
)
def test_hebbale_taylor_printed_values(line, text):
    """Each value of magsus.reference.hebbale_taylor is printed at the line it names."""
    assert text in seed_lines(HEBBALE, line, line)[0]


def _poles(text: str) -> tuple:
    """Poles written as 'a, b, c +- jd' (real poles, then one conjugate pair)."""
    *real, re_, im = _numbers(text)
    return (*real, complex(re_, im), complex(re_, -im))


def test_hebbale_taylor_kinds_and_poles():
    """The Hopf kinds, the four-magnet transients and the design poles of Tables 1 and 2 as
    the text states them."""
    assert "A stable supercritical limit cycle is predicted" in seed_lines(HEBBALE, 246, 246)[0]
    assert ht.TWO_HOPF_KIND == "supercritical"
    # an unstable cycle around the stable centre below the critical speed: subcritical
    assert "an unstable limit cycle will enclose the central" in seed_lines(HEBBALE, 284, 284)[0]
    assert ht.FOUR_HOPF_KIND == "subcritical"
    assert (
        "Two converge to the equilibrium point and one diverges" in seed_lines(HEBBALE, 286, 286)[0]
    )
    assert sorted(ht.FOUR_TRANSIENT_OUTCOMES) == ["converged", "converged", "diverged"]
    table1 = re.search(r"Poles at (.*?± j\d+)", seed_lines(HEBBALE, 471, 471)[0]).group(1)
    assert table1 == "-1000 , -100 ± j100"
    assert ht.TABLE_1_POLES == _poles(table1) == (-1000.0, -100 + 100j, -100 - 100j)
    table2 = re.search(r"are placed at \$(.*?)\$", seed_lines(HEBBALE, 232, 232)[0]).group(1)
    assert table2 == "-1000, -1000, -100 \\pm j100"
    assert ht.TABLE_2_POLES == _poles(table2) == (-1000.0, -1000.0, -100 + 100j, -100 - 100j)
