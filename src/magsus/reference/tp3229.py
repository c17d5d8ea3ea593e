"""Values printed in Groom & Britcher (1992), NASA TP-3229, "Open-Loop Characteristics of
Magnetic Suspension Systems Using Electromagnets Mounted in a Planar Array".

Seed: ``/work/shared/seeds/000_9f4b03777c321016.txt`` (line numbers for ``sed -n``). The
per-coil Tables A2-A5 are not here: they are the input of the built-in systems
``magsus/data/lgmss-*coil.toml``, with their repairs commented there.

Each constant names its equation or table and says where the print is damaged. The
extraction dropped most minus signs of the tables; eigenvector signs below follow the
"+/-" notation of Tables 1-10: the first sign belongs to the eigenvalue with positive real
(or imaginary) part, and that member is what is transcribed here.
"""

# ---------------------------------------------------------------- Table A1, eq 52
#: The suspended element of Table A1 (lines 488-498; kg, m^3, A/m) for which the paper's
#: B_xz = 0.096 T/m applies. The magnetization is printed "9.54931 x 10^-5": the exponent
#: sign is an extraction error (+5, A/m).
TABLE_A1_CORE = {"mass": 23.11, "volume": 2.4711e-3, "magnetization": 9.54931e5}

#: B_xz required to suspend the Table A1 core, T/m, as printed and used (p. 10, line 386:
#: "found to be 0.096 T/m from using equation (52)"; eq 52 itself gives 0.09607 with
#: g = 9.81 m/s^2).
EQ_52_BXZ = 0.096

# ---------------------------------------------------------------- equilibrium currents
# I_o/I_max by eq 54 (lines 392-444)
EQ_59 = [-0.7751, -0.2398, 0.6274, 0.6274, -0.2398]  # 5 coils
EQ_60 = [-0.7973, -0.3947, 0.3947, 0.7973, 0.3947, -0.3947]  # 6 coils
EQ_62 = [-0.8688, -0.5365, 0.1897, 0.7812, 0.7812, 0.1897, -0.5365]  # 7 coils
EQ_64 = [-0.9753, -0.6843, 0.0, 0.6843, 0.9753, 0.6843, 0.0, -0.6843]  # 8 coils

#: Equilibrium currents by number of coils, and the equation that prints them.
EQUILIBRIUM_CURRENTS = {5: EQ_59, 6: EQ_60, 7: EQ_62, 8: EQ_64}
EQUILIBRIUM_CURRENTS_SOURCE = {5: "eq 59", 6: "eq 60", 7: "eq 62", 8: "eq 64"}

# ---------------------------------------------------------------- B_x-null currents
# K_x and B_x = 0 added to eq 54 (lines 416-450)
EQ_61 = [-239.9959, 241.1959, -241.1959, 239.9959, -241.1959, 241.1959]  # 6 coils
EQ_63 = [-132.6562, 119.2667, -82.8908, 29.9521, 29.9521, -82.8908, 119.2667]  # 7 coils
EQ_65 = [-204.016, 144.012, 0.0, -144.012, 204.016, -144.012, 0.0, 144.012]  # 8 coils

#: B_x-null currents by number of coils, and the equation that prints them.
BX_NULL_CURRENTS = {6: EQ_61, 7: EQ_63, 8: EQ_65}
BX_NULL_SOURCE = {6: "eq 61", 7: "eq 63", 8: "eq 65"}

# ---------------------------------------------------------------- uncontrolled fields
# Tables 2, 5, 7, 9 (lines 674-806). The extraction scrambled the dotted-leader tables
# (labels and values shifted, minus signs lost); only entries whose row can be identified
# are kept. Signs: Bx < 0 (the array's net dipole points down with the currents of eqs
# 59-64; printed "0.0419", "0.0478", "-0.0514", "-0.0560"); Bxzz < 0 (printed "0.247 3",
# "-0.2001", "-0.1728", "-0.1425"). The zeros printed for By, Byz, Bzz etc. hold by symmetry.
TABLE_2 = {
    "Bx": -0.0419,
    "Byy": -0.0002,
    "Bxxx": 0.1842,
    "Bxyy": 0.0615,
    "Bxzz": -0.2473,
    "Bxzx": 0.0003,
    "Bzz": 0.0,
}  # 5 coils
TABLE_5 = {
    "Bx": -0.0478,
    "Byy": 0.0,
    "Bxxx": 0.1498,
    "Bxyy": 0.0503,
    "Bxzz": -0.2001,
    "Bzz": 0.0,
}  # 6 coils
TABLE_7 = {
    "Bx": -0.0514,
    "Byy": -0.0001,
    "Bxxx": 0.1305,
    "Bxyy": 0.0438,
    "Bxzz": -0.1728,
    "Bxzx": -0.0002,
    "Bzz": 0.0,
}  # 7 coils
TABLE_9 = {
    "Bx": -0.0560,
    "Byy": 0.0,
    "Bxxx": 0.1083,
    "Bxyy": 0.0365,
    "Bxzz": -0.1425,
    "Bzz": 0.0,
}  # 8 coils

#: Uncontrolled fields by number of coils, and the table that prints them.
UNCONTROLLED = {5: TABLE_2, 6: TABLE_5, 7: TABLE_7, 8: TABLE_9}
UNCONTROLLED_SOURCE = {5: "Table 2", 6: "Table 5", 7: "Table 7", 8: "Table 9"}

# ---------------------------------------------------------------- modes
# Each mode: (eigenvalue of the '+' member in rad/s as a complex number, label, printed
# eigenvector components of that member, state -> value). States not listed print 0.
# Unreadable components are left out (see EIGENVECTOR_UNREADABLE).
_R, _I = 1.0, 1.0j

# Table 1 (lines 657-672): five coils, only B_xz = 0.096 T/m present
TABLE_1 = [
    (7.7995 * _R, "tumbling", {"Omega_y": 1.0, "theta_y": 0.128, "V_x": -0.161, "x": -0.021}),
    (7.7995 * _I, "rocking", {"Omega_y": 1.0, "theta_y": -0.128j, "V_x": 0.161, "x": -0.021j}),
]
# Table 3 (lines 691-706): five coils, B_xz and B_x present. Mode 2 printed "+/-1.474i":
# 4.474i, as its own eigenvector shows (theta_y = Omega_y/lambda = -0.223i -> |lambda| = 4.48).
TABLE_3 = [
    (
        13.596 * _R,
        "compass-needle (pitch)",
        {"Omega_y": 1.0, "theta_y": 0.074, "V_x": -0.053, "x": -0.004},
    ),
    (4.474 * _I, "rocking", {"Omega_y": 1.0, "theta_y": -0.223j, "V_x": 0.490, "x": -0.109j}),
    (12.839 * _R, "compass-needle (yaw)", {"Omega_z": 1.0, "theta_z": 0.078}),
]
# Table 4 (lines 708-722): five coils, all fields of Table 2. Mode 4 printed "5.05i":
# 5.025i, as its eigenvector shows (z = V_z/lambda = -0.199i). Garbled components: mode 1
# V_x "-0758" (-0.058), mode 2 theta_y "0.7557i" (0.557i) and V_x "0.4.75" (left out:
# x = -0.248i fixes it at 0.445), mode 5 Omega_z "0.0.75" (left out; theta_z = 0.002 with
# lambda = 2.505 gives 0.005).
TABLE_4 = [
    (
        13.669 * _R,
        "compass-needle (pitch)",
        {"Omega_y": 1.0, "theta_y": 0.073, "V_x": -0.058, "x": -0.004},
    ),
    (1.794 * _I, "rocking", {"Omega_y": 1.0, "theta_y": -0.557j, "V_z": 0.001, "x": -0.248j}),
    (12.839 * _R, "compass-needle (yaw)", {"Omega_z": 1.0, "theta_z": 0.078}),
    (
        5.025 * _I,
        "vertical oscillation (z)",
        {"Omega_y": -0.003, "theta_y": 0.001j, "V_x": -0.001, "V_z": 1.0, "z": -0.199j},
    ),
    (2.505 * _R, "translational divergence (y)", {"theta_z": 0.002, "V_y": 1.0, "y": 0.399}),
]
# Table 6 (lines 742-756): six coils
TABLE_6 = [
    (
        14.402 * _R,
        "compass-needle (pitch)",
        {"Omega_y": 1.0, "theta_y": 0.069, "V_x": -0.051, "x": -0.004},
    ),
    (1.993 * _I, "rocking", {"Omega_y": 1.0, "theta_y": -0.502j, "V_x": 0.509, "x": -0.255j}),
    (13.717 * _R, "compass-needle (yaw)", {"Omega_z": 1.0, "theta_z": 0.073}),
    (4.520 * _I, "vertical oscillation (z)", {"V_z": 1.0, "z": -0.221j}),
    (2.267 * _R, "translational divergence (y)", {"V_y": 1.0, "y": 0.441}),
]
# Table 8 (lines 776-790): seven coils. Mode 4 theta_y printed "-/+0.001" and x "0.001"
# without the imaginary unit (they are imaginary: theta_y = Omega_y/lambda); left out, so
# they are compared with 0 (within the 0.002 tolerance either way).
TABLE_8 = [
    (
        14.834 * _R,
        "compass-needle (pitch)",
        {"Omega_y": 1.0, "theta_y": 0.067, "V_x": -0.047, "x": -0.003},
    ),
    (
        2.139 * _I,
        "rocking",
        {"Omega_y": 1.0, "theta_y": -0.468j, "V_x": 0.548, "V_z": -0.001, "x": -0.256j},
    ),
    (14.218 * _R, "compass-needle (yaw)", {"Omega_z": 1.0, "theta_z": 0.070}),
    (
        4.201 * _I,
        "vertical oscillation (z)",
        {"Omega_y": 0.002, "V_x": 0.001, "V_z": 1.0, "z": -0.238j},
    ),
    (
        2.116 * _R,
        "translational divergence (y)",
        {"Omega_z": 0.003, "theta_z": 0.001, "V_y": 1.0, "y": 0.473},
    ),
]
# Table 10 (lines 808-822): eight coils
TABLE_10 = [
    (
        15.384 * _R,
        "compass-needle (pitch)",
        {"Omega_y": 1.0, "theta_y": 0.065, "V_x": -0.043, "x": -0.003},
    ),
    (2.311 * _I, "rocking", {"Omega_y": 1.0, "theta_y": -0.433j, "V_x": 0.598, "x": -0.259j}),
    (14.841 * _R, "compass-needle (yaw)", {"Omega_z": 1.0, "theta_z": 0.067}),
    (3.814 * _I, "vertical oscillation (z)", {"V_z": 1.0, "z": -0.262j}),
    (1.930 * _R, "translational divergence (y)", {"V_y": 1.0, "y": 0.518}),
]

#: The mode tables by name.
MODES = {
    "table1": TABLE_1,
    "table3": TABLE_3,
    "table4": TABLE_4,
    "table6": TABLE_6,
    "table8": TABLE_8,
    "table10": TABLE_10,
}

#: Which system (number of coils) and which reduced case each mode table belongs to.
MODE_TABLE_CASE = {
    "table1": (5, "bxz_only"),
    "table3": (5, "bxz_bx"),
    "table4": (5, "full"),
    "table6": (6, "full"),
    "table8": (7, "full"),
    "table10": (8, "full"),
}

#: |eigenvalue| as printed where ``MODES`` holds a repair: (table, mode index) -> printed.
EIGENVALUES_PRINTED = {("table3", 1): 1.474, ("table4", 3): 5.05}

#: Eigenvector components the extraction garbled beyond reading (not compared):
#: (table, mode index) -> states (Table 4 mode 2 V_x "0.4.75", mode 5 Omega_z "0.0.75").
EIGENVECTOR_UNREADABLE = {("table4", 1): {"V_x"}, ("table4", 4): {"Omega_z"}}

# Table 3 note (p. 11, line 397): with only B_x present both compass-needle modes are
# 12.862 rad/s (ref. 3). Not a table of this paper's model; not tested.
