"""Values printed in Meeker (1996), "Optimal Solutions to the Inverse Problem in Quadratic
Magnetic Actuators", PhD dissertation, University of Virginia.

Seed: ``/work/shared/seeds/002_4a8b24d5725b9ee4.txt`` (line numbers for ``sed -n``).

Each constant names its equation, section, table or appendix and says where the print is
damaged; where a printed value is wrong, the printed value is kept and the repair is kept
beside it. Tests compare computed values against these at the printed precision (tolerance =
half a unit in the last printed digit, plus round-off: ``TOL6``, ``TOL3``). The 8-pole bearing
values of chapters 8-9 and the appendices are in the non-dimensional units of eqs. A.1-A.4.
"""

import numpy as np

#: Tolerance for six-significant-digit prints: half a unit in the 6th decimal, plus round-off.
TOL6 = 5.1e-7
#: Tolerance for three-decimal prints.
TOL3 = 5.1e-4

# ================================================================ ch 3 (lines 426-680)
# ------------------------------------------------------ eq. 3.21 (lines 561-567)
# b = (mu0 N / (9 g_o)) * EQ_3_21 i  for the asymmetric bearing of Table 3.1
EQ_3_21 = np.array(
    [
        [8, -4, -6, -2, -1, -4],
        [-1, 14, -6, -2, -1, -4],
        [-1, -4, 21, -2, -1, -4],
        [-1, -4, -6, 16, -1, -4],
        [-1, -4, -6, -2, 8, -4],
        [-1, -4, -6, -2, -1, 14],
    ],
    dtype=float,
)

# eqs. 3.22-3.23 (lines 568-577): printed with the opposite sign to eq. 3.17 (they list +cos,
# +sin)
EQ_3_22_DIAG = np.array([1.0, 0.6840, -1.1472, -0.9397, -0.5, 1.2856])
EQ_3_23_DIAG = np.array([0.0, 1.8794, 1.6383, 0.3420, -0.8660, -1.5321])

# eq. 3.24 (lines 578-582; Gram-Schmidt of the rows of N)
EQ_3_24_K = np.array(
    [
        [0.447214, 0.255551, 0.337645, 0.487556, 0.182932],
        [-0.894427, 0.127775, 0.168823, 0.243778, 0.0914661],
        [0.0, -0.958315, 0.112548, 0.162519, 0.0609774],
        [0.0, 0.0, -0.919145, 0.243778, 0.0914661],
        [0.0, 0.0, 0.0, -0.785507, 0.182932],
        [0.0, 0.0, 0.0, 0.0, -0.955312],
    ]
)

# eqs. 3.25-3.26 (lines 583-591), printed as (a mu0 N^2 / g_o^2) * matrix. The printed
# numbers are already K'M K in N/A^2 for a = 1 cm^2, g_o = 1 mm, N = 200: the prefactor
# (= 5.0265 N/A^2) counts the units twice, so the printed values are 5.03 times the
# non-dimensional ones. Entry (1,1) of eq. 3.25 is 4.762907, printed 4.762 (truncated).
EQ_3_25 = np.array(
    [
        [4.762, 1.865, 0.983, -0.395, -3.105],
        [1.865, -12.882, 5.985, 2.487, 0.862],
        [0.983, 5.985, -7.667, 1.203, 2.126],
        [-0.395, 2.487, 1.203, -1.196, 1.731],
        [-3.105, 0.862, 2.126, 1.731, 8.076],
    ]
)
EQ_3_26 = np.array(
    [
        [9.681, -9.828, -2.484, -0.175, -0.533],
        [-9.828, 23.695, -2.955, 0.426, 0.464],
        [-2.484, -2.955, 3.961, 0.444, 0.817],
        [-0.175, 0.426, 0.444, -1.891, 0.673],
        [-0.533, 0.464, 0.817, 0.673, -8.581],
    ]
)

# ------------------------------------------------------ eqs. 3.29-3.35 (lines 600-647)
# eq. 3.29: b = (mu0 N / (6 g_o)) * (6 I - ones)
EQ_3_29 = 6 * np.eye(6) - np.ones((6, 6))
# eq. 3.28 lost its fifth loop row (R5 phi5 - R6 phi6 = N i5 - N i6) in print.
# eqs. 3.33-3.35: M = -(mu0 a N^2 / (12 g_o^2)) * matrix (times d for M_beta)
EQ_3_33 = np.array(
    [
        [-4, 1, 1, 0, 1, 1],
        [1, 0, 0, -1, 0, 0],
        [1, 0, 0, -1, 0, 0],
        [0, -1, -1, 4, -1, -1],
        [1, 0, 0, -1, 0, 0],
        [1, 0, 0, -1, 0, 0],
    ],
    float,
)
EQ_3_34 = np.array(
    [
        [0, 1, 1, 0, -1, -1],
        [1, -4, 2, 1, 0, 0],
        [1, 2, -4, 1, 0, 0],
        [0, 1, 1, 0, -1, -1],
        [-1, 0, 0, -1, 4, -2],
        [-1, 0, 0, -1, -2, 4],
    ],
    float,
)
# eq. 3.35 is printed with five rows: row 4 is lost. Printed rows 1-3 are rows 1-3, printed
# rows 4-5 are rows 5-6. Row 4 is restored from column 4 by symmetry: (0, 1, -1, 0, 1, -1).
EQ_3_35_PRINTED_ROWS = np.array(
    [
        [0, 1, -1, 0, 1, -1],
        [1, -4, 0, 1, 2, 0],
        [-1, 0, 4, -1, 0, -2],
        [1, 2, 0, 1, -4, 0],
        [-1, 0, -2, -1, 0, 4],
    ],
    float,
)
EQ_3_35_ROW_INDEX = [0, 1, 2, 4, 5]

# ================================================================ ch 8 (lines 1690-1987)
# ---------------------------------------------------- section 8.1.1 (lines 1760-1800)
# 4-pole bearing, c = a n^2 mu0 / g_o^2
SEC_8_1_1_MX = np.array(
    [
        [0.25, -0.125, 0, -0.125],
        [-0.125, 0, 0.125, 0],
        [0, 0.125, -0.25, 0.125],
        [-0.125, 0, 0.125, 0],
    ]
)
SEC_8_1_1_MY = np.array(
    [
        [0, -0.125, 0, 0.125],
        [-0.125, 0.25, -0.125, 0],
        [0, -0.125, 0, 0.125],
        [0.125, 0, 0.125, -0.25],
    ]
)
SEC_8_1_1_P = np.array([[1, 0, 1], [0, 1, 1], [-1, 0, 1], [0, -1, 1]], float)
SEC_8_1_1_AX = np.array(
    [
        [0, 0.125, -0.25, 0.125],
        [-0.125, 0, 0.125, 0],
        [0.25, -0.125, 0, -0.125],
        [-0.125, 0, 0.125, 0],
    ]
)
SEC_8_1_1_AY = np.array(
    [
        [0, -0.125, 0, 0.125],
        [0.125, 0, 0.125, -0.25],
        [0, -0.125, 0, 0.125],
        [-0.125, 0.25, -0.125, 0],
    ]
)
SEC_8_1_1_B = np.array([[0.5, -0.5, 0.5, -0.5]])
SEC_8_1_1_DX = np.array([[0.5, 0, -0.5, 0]])
SEC_8_1_1_DY = np.array([[0, -0.5, 0, 0.5]])


def sec_8_1_1_W(q: float, c: float) -> np.ndarray:
    """The printed W of section 8.1.1 (coil 1 failed), as a function of q and c."""
    return np.array(
        [
            [0, 0, 0],
            [-q, -1 / (c * q), -1 / (c * q)],
            [0, -2 / (c * q), 0],
            [-q, -1 / (c * q), 1 / (c * q)],
        ]
    )


# ------------------------------------------------------ eq. 8.8 / 8.9 (lines 1834-1843)
EQ_8_8_W = np.array(
    [
        [0.136293, -0.314259, 0.610881],
        [0.205067, -0.0433335, 0.233348],
        [0.461968, -0.409403, 0.67415],
        [0.697068, 0.261145, -0.475498],
        [-0.0278216, 0.227161, -0.158715],
    ]
)
EQ_8_9 = np.array(
    [
        [0.6041, -0.1210, 0.2996],
        [0.1497, 0.2909, -0.5332],
        [-0.0329, 0.0517, -0.2347],
        [-0.2572, 0.4607, -0.7501],
        [-0.5526, -0.1636, 0.3445],
        [0.0266, -0.2170, 0.1516],
    ]
)

# ================================================================ Appendix A (lines 2656-2730)
# Non-dimensional symmetric 8-pole bearing, pole 1 at 22.5 deg (brg.dat, A.2.3; the printed
# g_j formula would put it at 67.5 deg).
# M_x: the printed columns 1-2 are garbled (7 and 9 entries); columns 3-8 are printed with
# 8 entries each but three entries are wrong: (5,4) printed 0.0115485 (is 0.115485),
# (5,6) printed -0.0816602 (is +), (3,8) printed +0.0338248 (is -). Columns 3-8 as printed:
APP_A_MX_COLS_3_8_PRINTED = np.array(
    [
        [-0.0338248, 0, -0.143506, 0.0816602, 0.0816602, 0.0478354, 0, -0.0338248],
        [0, 0.0338248, 0.0816602, -0.346455, 0.0115485, 0.0816602, 0.0338248, 0],
        [0, 0.0338248, 0.0816602, 0.115485, -0.346455, 0.0816602, 0.0338248, 0],
        [-0.0338248, 0, 0.0478354, 0.0816602, -0.0816602, -0.143506, 0, -0.0338248],
        [-0.0816602, -0.0478354, 0, 0.0338248, 0.0338248, 0, 0.143506, -0.0816602],
        [-0.115485, -0.0816602, 0.0338248, 0, 0, -0.0338248, -0.0816602, 0.346455],
    ]
).T
APP_A_MX_REPAIRS = {(4, 3): 0.115485, (4, 5): 0.0816602, (2, 7): -0.0338248}  # 0-based
APP_A_MX_TOPLEFT = np.array([[0.346455, -0.0816602], [-0.0816602, 0.143506]])
# M_y: column 5 is printed with a duplicated 0.0816602 (9 entries; removed here) and
# column 8 has entries 3-5 garbled; columns 1-7 (and (8,8) = -0.143506) are tested.
APP_A_MY_COLS_1_7 = np.array(
    [
        [0.143506, -0.0816602, -0.0816602, -0.0478354, 0, 0.0338248, 0.0338248, 0],
        [-0.0816602, 0.346455, -0.115485, -0.0816602, -0.0338248, 0, 0, -0.0338248],
        [-0.0816602, -0.115485, 0.346455, -0.0816602, -0.0338248, 0, 0, -0.0338248],
        [-0.0478354, -0.0816602, -0.0816602, 0.143506, 0, 0.0338248, 0.0338248, 0],
        [0, -0.0338248, -0.0338248, 0, -0.143506, 0.0816602, 0.0816602, 0.0478354],
        [0.0338248, 0, 0, 0.0338248, 0.0816602, -0.346455, 0.115485, 0.0816602],
        [0.0338248, 0, 0, 0.0338248, 0.0816602, 0.115485, -0.346455, 0.0816602],
    ]
).T
APP_A_MY_88 = -0.143506

APP_A_DMX_DX = np.array(
    [
        [0.595971, -0.106694, -0.0183058, -0.0441942, -0.0441942, -0.0183058, -0.106694, -0.257583],
        [-0.106694, 0.154029, 0.0441942, -0.0183058, -0.0183058, 0.0441942, 0.00758252, -0.106694],
        [-0.0183058, 0.0441942, 0.154029, -0.106694, -0.106694, 0.00758252, 0.0441942, -0.0183058],
        [-0.0441942, -0.0183058, -0.106694, 0.595971, -0.257583, -0.106694, -0.0183058, -0.0441942],
        [-0.0441942, -0.0183058, -0.106694, -0.257583, 0.595971, -0.106694, -0.0183058, -0.0441942],
        [-0.0183058, 0.0441942, 0.00758252, -0.106694, -0.106694, 0.154029, 0.0441942, -0.0183058],
        [-0.106694, 0.00758252, 0.0441942, -0.0183058, -0.0183058, 0.0441942, 0.154029, -0.106694],
        [-0.257583, -0.106694, -0.0183058, -0.0441942, -0.0441942, -0.0183058, -0.106694, 0.595971],
    ]
)
APP_A_DMX_DY = np.array(
    [
        [0.220971, -0.150888, -0.0441942, 0, -0.0441942, -0.0258883, 0.0441942, 0],
        [-0.150888, 0.220971, 0, 0.0441942, -0.0258883, -0.0441942, 0, -0.0441942],
        [-0.0441942, 0, -0.220971, 0.150888, 0.0441942, 0, 0.0441942, 0.0258883],
        [0, 0.0441942, 0.150888, -0.220971, 0, -0.0441942, 0.0258883, 0.0441942],
        [-0.0441942, -0.0258883, 0.0441942, 0, 0.220971, -0.150888, -0.0441942, 0],
        [-0.0258883, -0.0441942, 0, -0.0441942, -0.150888, 0.220971, 0, 0.0441942],
        [0.0441942, 0, 0.0441942, 0.0258883, -0.0441942, 0, -0.220971, 0.150888],
        [0, -0.0441942, 0.0258883, 0.0441942, 0, 0.0441942, 0.150888, -0.220971],
    ]
)
# dM_y/dx: rows 1-6 are damaged by the extraction ("0 0441 942", "0.0111012" for 0, ...);
# rows 7-8 are intact. The printed layout is identical to dM_x/dy (energy reciprocity).
APP_A_DMY_DX_ROWS_7_8 = np.array(
    [
        [0.0441942, 0, 0.0441942, 0.0258883, -0.0441942, 0, -0.220971, 0.150888],
        [0, -0.0441942, 0.0258883, 0.0441942, 0, 0.0441942, 0.150888, -0.220971],
    ]
)
APP_A_DMY_DY = np.array(
    [
        [0.154029, -0.106694, -0.106694, 0.00758252, 0.0441942, -0.0183058, -0.0183058, 0.0441942],
        [-0.106694, 0.595971, -0.257583, -0.106694, -0.0183058, -0.0441942, -0.0441942, -0.0183058],
        [-0.106694, -0.257583, 0.595971, -0.106694, -0.0183058, -0.0441942, -0.0441942, -0.0183058],
        [0.00758252, -0.106694, -0.106694, 0.154029, 0.0441942, -0.0183058, -0.0183058, 0.0441942],
        [0.0441942, -0.0183058, -0.0183058, 0.0441942, 0.154029, -0.106694, -0.106694, 0.00758252],
        [-0.0183058, -0.0441942, -0.0441942, -0.0183058, -0.106694, 0.595971, -0.257583, -0.106694],
        [-0.0183058, -0.0441942, -0.0441942, -0.0183058, -0.106694, -0.257583, 0.595971, -0.106694],
        [0.0441942, -0.0183058, -0.0183058, 0.0441942, 0.00758252, -0.106694, -0.106694, 0.154029],
    ]
)


# ================================================================ ch 7 (lines 1520-1689)
#: Bias magnitudes c of Figure 7.2 (section 7.2, 1-dof example, i_o = c (1, 1); line 1658).
SEC_7_2_BIAS_LEVELS = (0.5, 0.375, 0.25, 0.125, 0.05)

# ================================================================ ch 9 (lines 1988-2270)
#: Bias level of the 8-pole examples, i_o = 0.25 {1,-1,1,-1,1,-1,1,-1} (sections 9.2, 9.4;
#: line 2237).
SEC_9_2_BIAS = 0.25

#: "a saturation flux density is achieved at f = 0.713" (section 9.2, full back iron,
#: c = 0.25; line 2097). Not reproduced as a first-saturation force: 0.713 =
#: (1 / b_max(|f| = 1))^2, the eq. 8.21 rule applied to the direct law (see docs/direct.md).
SEC_9_2_SATURATION_FORCE = 0.713

#: "... compared with 1.0 for the bias linearization scheme with full back iron" (section 9.2,
#: line 2097).
SEC_9_2_BIAS_LINEARIZATION_FORCE = 1.0

#: "The full load realizable by the bias linearization scheme (f = 1.0) has been attained in
#: every direction" with |b| <= 1 (section 9.4, lines 2237-2270).
SEC_9_4_HARD_SATURATION_FORCE = 1.0

# 2-horseshoe example (section 9.3.1, lines 2130-2158): i_o (eq. 9.20), converged initial
# state, f_max.
SEC_9_3_1_BIAS_CURRENT = 2.62  # A, eq. 9.20
SEC_9_3_1_B0 = 0.403  # T, b_1 = b_2 after the Newton-Raphson steps
SEC_9_3_1_H0 = 63.36  # A/m, h_1 = h_2
SEC_9_3_1_F_MAX = 400.0  # N
SEC_9_3_1_NEWTON_STEPS = 3  # "About 3 steps of a Newton-Raphson iteration"

# ================================================================ ch 10 (lines 2271-2567)
# Magnetic Stereotaxis System, section 10.2: Tables 10.2-10.5. Currents in amperes (per
# turn) per newton of force, coil order -X, +X, -Y, +Y, -Z, +Z; alpha in tesla per newton
# (b = -alpha f_d); skid angles in degrees.

#: Table 10.2 test points, cm (lines 2485-2493).
TABLE_10_2_POINTS_CM = np.array(
    [
        [1.50, 7.40, -4.68],
        [2.88, 2.09, -2.89],
        [-5.78, 0.28, -4.34],
        [4.15, -7.29, 6.79],
        [5.00, 5.00, 0.00],
        [-3.30, -4.23, 5.04],
    ]
)

#: Table 10.2 desired force directions (as printed; normalised before use).
TABLE_10_2_DIRECTIONS = np.array(
    [
        [-0.936, 0.338, -0.094],
        [0.736, -0.624, 0.259],
        [-0.101, -0.678, -0.727],
        [0.456, -0.234, -0.858],
        [0.707, 0.707, 0.00],
        [0.506, -0.046, 0.860],
    ]
)

#: Table 10.3 (lines 2506-2516), no skid: example -> (currents, alpha). 1.6 has no solution
#: (alpha from eq 10.15 is negative): its currents are printed "-".
TABLE_10_3 = {
    "1.1": ((20161, 20165, 1389, 13041, 14300, 15803), 0.0),
    "1.2": ((-3847, 4082, 5616, -1675, -990, 639), 40.7),
    "1.3": ((-3735, -5304, -3057, -3112, -2348, -1571), 0.0),
    "1.4": ((6496, 6580, 5000, 2805, 2506, 4002), 0.0),
    "1.5": ((669, -16, 669, -16, -1359, -1359), 0.85),
    "1.6": (None, -4.18),
}

#: Table 10.4 (lines 2525-2535), limited skid (20 degrees): example -> (currents, alpha,
#: skid angle).
TABLE_10_4 = {
    "2.1": ((1196, 855, 856, 191, -477, -1717), 0.0, 19.9),
    "2.2": ((-431, 1068, 1721, 154, -778, -1671), 8.05, 19.9),
    "2.3": ((-610, -2755, 971, 730, 441, 917), 0.94, 8.49),
    "2.4": ((3052, 2709, 1533, -1073, 1994, 1698), 0.0, 18.04),
    "2.5": ((669, -16, 669, -16, -1360, -1360), 0.85, 0.0),
    "2.6": ((600, 1282, -574, -2089, 1214, 577), 0.97, 8.94),
}

#: Table 10.5 (lines 2556-2566), unlimited skid, as printed: example -> (currents, up to the
#: sign of the whole vector; alpha; skid angle). Print error: row 3.2 prints the +Z current
#: as 2290; the physics (and the size of the other entries) gives about 290 (the "2" is
#: spurious): see ``TABLE_10_5_REPAIRED``.
TABLE_10_5 = {
    "3.1": ((-1832, -273, 69, 1116, 1025, 226), 9.73, 90.58),
    "3.2": ((135, -1442, 1334, -251, -226, 2290), 9.08, 103.68),
    "3.3": ((362, -298, 1537, -277, -953, -784), 8.69, 83.75),
    "3.4": ((-1132, 942, -1423, 993, 2210, -724), 16.78, 57.81),
    "3.5": ((-31, -849, 31, 849, 0, 0), 8.09, 90.0),
    "3.6": ((-459, 1439, 254, -297, 91, -1186), 10.8, 118.02),
}

#: Table 10.5 with the print error of row 3.2 repaired (+Z 2290 -> 290).
TABLE_10_5_REPAIRED = dict(TABLE_10_5)
TABLE_10_5_REPAIRED["3.2"] = ((135, -1442, 1334, -251, -226, 290), 9.08, 103.68)

# ================================================================ Appendix A.1-A.2, B.2
# The fault-tolerant symmetric 8-pole bearing (lines 2733-2830, 3623-3700, 4051-4169).

#: The 11 unique failure maps, "1" = active coil (App. A.1 table "Coils On", lines 2737-2748).
APP_A_1_CASES = (
    "11111111",
    "01111111",
    "00111111",
    "01011111",
    "01101111",
    "01110111",
    "00011111",
    "00101111",
    "00110111",
    "01010111",
    "01011011",
)

#: Relative load capacity in percent of case 1 (App. A.1 table, lines 2756-2767).
APP_A_1_RELATIVE_LOAD_CAPACITY = (
    100.0,
    100.0,
    48.0,
    44.0,
    51.3,
    56.5,
    14.0,
    26.0,
    36.7,
    41.0,
    31.3,
)

#: f_max of case 1 (and case 2), App. A.1.1-A.1.2 (lines 2784, 2790).
APP_A_1_F_MAX_CASE1 = 0.923782
#: f_max printed for case 10 (App. A.1.10, line 2823).
APP_A_1_F_MAX_CASE10 = 0.378526

#: "93 different ways that a bearing can fail between 0 and 3 coils" (App. A.1, line 2735).
APP_A_1_N_MAPS_0_TO_3 = 93

#: Back iron and journal widths relative to the legs used for b_max (App. A.1; the half back
#: iron bearing of App. B.2, line 4163).
APP_A_1_BACK_IRON_WIDTH = 0.5
APP_A_1_JOURNAL_WIDTH = 0.5

#: Sample run of findw.c for case 11 (App. A.2.5, lines 3653-3700): f_max and the printed W
#: (rows = coils 1-8; columns bias, x, y). brg.dat (App. A.2.3) puts pole 1 at 22.5 degrees.
APP_A_2_5_F_MAX = 0.290706
APP_A_2_5_W = np.array(
    [
        [0.000000, 0.000000, 0.000000],
        [-0.642233, -0.019391, -1.541162],
        [0.000000, 0.000000, 0.000000],
        [-0.530964, 2.098009, -1.183733],
        [0.078041, -0.261275, -1.308100],
        [0.000000, 0.000000, 0.000000],
        [-0.653558, 0.598380, 0.436182],
        [-0.055513, 2.256527, -0.862093],
    ]
)
#: The sample run's reported best f_max after each improvement (App. A.2.5 listing).
APP_A_2_5_HISTORY = (
    0.078109,
    0.090939,
    0.164693,
    0.183287,
    0.213848,
    0.228720,
    0.232852,
    0.238559,
    0.263614,
    0.276421,
    0.290706,
)

#: App. B.2 (lines 4152-4169): W for the one-pole failure case with no component along
#: (1..1) (rows = coils; coils 1 and 5 carry no current), f_max = 0.554178 "for a half back
#: iron bearing".
APP_B_2_F_MAX = 0.554178
APP_B_2_W = np.array(
    [
        [0.000000, 0.000000, 0.000000],
        [-0.392383, -0.643138, -0.801866],
        [0.284591, -0.317674, 0.766932],
        [-0.392383, 1.021772, -0.112238],
        [0.000000, 0.000000, 0.000000],
        [0.392383, -0.643138, -0.801866],
        [-0.284591, -0.317674, 0.766932],
        [0.392383, 1.021772, -0.112238],
    ]
)

#: App. B.2 (line 4152): worst-case ring current over the fault catalogue ("i_max = 7.7",
#: on the one-coil-failed case), and without the one-coil case ("i_max = 4.4").
APP_B_2_RING_I_MAX_ALL = 7.7
APP_B_2_RING_I_MAX_WITHOUT_ONE_COIL = 4.4
