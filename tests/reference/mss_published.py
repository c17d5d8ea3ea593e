"""Published values of Meeker (1996), section 10.2: Tables 10.2-10.5 (Magnetic Stereotaxis
System), transcribed independently of ``magsus.systems.stereotaxis.PUBLISHED``.

Currents in amperes (per turn) per newton of force, coil order -X, +X, -Y, +Y, -Z, +Z;
alpha in tesla per newton (b = -alpha f_d); skid angles in degrees.

Print errors: Table 10.5 row 3.2 prints the +Z current as 2290; the physics (and the size of
the other entries) gives about 290 (the "2" is spurious).  The printed value is kept here and
the repair is applied in the tests (``TABLE_10_5_REPAIRED``).
"""

POINTS_CM = [  # Table 10.2
    (1.50, 7.40, -4.68), (2.88, 2.09, -2.89), (-5.78, 0.28, -4.34),
    (4.15, -7.29, 6.79), (5.00, 5.00, 0.00), (-3.30, -4.23, 5.04)]

DIRECTIONS = [  # Table 10.2
    (-0.936, 0.338, -0.094), (0.736, -0.624, 0.259), (-0.101, -0.678, -0.727),
    (0.456, -0.234, -0.858), (0.707, 0.707, 0.00), (0.506, -0.046, 0.860)]

TABLE_10_3 = {  # no skid; 1.6 has no solution (alpha from eq 10.15 is negative)
    "1.1": ((20161, 20165, 1389, 13041, 14300, 15803), 0.0),
    "1.2": ((-3847, 4082, 5616, -1675, -990, 639), 40.7),
    "1.3": ((-3735, -5304, -3057, -3112, -2348, -1571), 0.0),
    "1.4": ((6496, 6580, 5000, 2805, 2506, 4002), 0.0),
    "1.5": ((669, -16, 669, -16, -1359, -1359), 0.85),
    "1.6": (None, -4.18),
}

TABLE_10_4 = {  # limited skid (20 degrees): currents, alpha, skid angle
    "2.1": ((1196, 855, 856, 191, -477, -1717), 0.0, 19.9),
    "2.2": ((-431, 1068, 1721, 154, -778, -1671), 8.05, 19.9),
    "2.3": ((-610, -2755, 971, 730, 441, 917), 0.94, 8.49),
    "2.4": ((3052, 2709, 1533, -1073, 1994, 1698), 0.0, 18.04),
    "2.5": ((669, -16, 669, -16, -1360, -1360), 0.85, 0.0),
    "2.6": ((600, 1282, -574, -2089, 1214, 577), 0.97, 8.94),
}

TABLE_10_5 = {  # unlimited skid: currents (up to the sign of the whole vector), alpha, skid
    "3.1": ((-1832, -273, 69, 1116, 1025, 226), 9.73, 90.58),
    "3.2": ((135, -1442, 1334, -251, -226, 2290), 9.08, 103.68),
    "3.3": ((362, -298, 1537, -277, -953, -784), 8.69, 83.75),
    "3.4": ((-1132, 942, -1423, 993, 2210, -724), 16.78, 57.81),
    "3.5": ((-31, -849, 31, 849, 0, 0), 8.09, 90.0),
    "3.6": ((-459, 1439, 254, -297, 91, -1186), 10.8, 118.02),
}

TABLE_10_5_REPAIRED = dict(TABLE_10_5)
TABLE_10_5_REPAIRED["3.2"] = ((135, -1442, 1334, -251, -226, 290), 9.08, 103.68)
