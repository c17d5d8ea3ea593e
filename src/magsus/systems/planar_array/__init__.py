"""Planar-array magnetic suspension of a permanent-magnet core (Groom & Britcher 1992,
NASA TP-3229): one home for the system kind ``"planar-array"``.

=================  ===========================================================================
module             what it holds
=================  ===========================================================================
``schema``         the TOML file format (core, coils, printed coefficient table) and ``load_lgmss``
``core``           the suspended core (Table A1) and the B_xz its equilibrium needs (eq 52)
``coefficients``   per-coil fields at the core: printed (Tables A2-A5) or from the geometry
``equilibrium``    equilibrium currents (eqs 50-58): minimum 2-norm and minimum infinity-norm
``linear``         the linearized model: A (eq 40), B (eq 49), outputs
``modes``          open-loop modes, their labels and '+' members (Tables 1, 3, 4, 6, 8, 10)
``bx_null``        the B_x-null problem (eqs 61, 63, 65)
``analysis``       the standard analysis of one configuration (:func:`analyze`)
``yaw``            currents and eigenvalues versus yaw (eqs 55-58, Figs 3-6), modes followed
=================  ===========================================================================

Conventions (those of the paper): z up, core centre at the origin, core magnetized along the
body x axis; coil n at azimuth phi_n; positive current makes a coil's dipole point down.
Currents are normalized, ``I/I_max`` (the per-coil coefficients are at maximum current),
fields are in T, T/m, T/m^2. State vector (eq 30): ``[Omega_y, Omega_z, theta_y, theta_z,
V_x, V_y, V_z, x, y, z]`` (rad/s, rad, m/s, m).
"""

from magsus.systems.planar_array.analysis import (
    SuspensionAnalysis,
    analyze,
    coil_limit_verdict,
)
from magsus.systems.planar_array.bx_null import (
    BxNull,
    bx_null,
)
from magsus.systems.planar_array.coefficients import (
    GEOMETRY_RTOL,
    PRINTED_HALF_UNIT,
    TABLE_GEOMETRY_TOL,
    CoilCoefficients,
    coefficients,
    coil_array,
    complete_tensor,
    geometry_coefficients,
    published_coefficients,
    reference_tensor,
    rotation_z,
    table_geometry_check,
)
from magsus.systems.planar_array.core import (
    BXZ_EQUILIBRIUM,
    G_TP3229,
    PAPER_CORE_RTOL,
    TABLE_A1_CORE,
    CoreParameters,
    EquilibriumBxz,
    resolve_bxz,
)
from magsus.systems.planar_array.equilibrium import (
    CONTROLLED,
    ILL_CONDITIONED,
    LP_RTOL,
    Equilibrium,
    InfNormSolution,
    body_frame,
    control_matrix,
    equilibrium,
    min_inf_norm_currents,
    required_fields,
    solve_currents,
    uncontrolled_fields,
)
from magsus.systems.planar_array.linear import (
    POSITION_STATES,
    STATE_NAMES,
    input_matrix,
    output_matrix,
    reduced_fields,
    system_matrix,
    weighting_matrix,
)
from magsus.systems.planar_array.modes import (
    Mode,
    eigenmodes,
    label_mode,
    normalize_vector,
    plus_modes,
)
from magsus.systems.planar_array.schema import (
    FIELD_NAMES,
    MAX_COILS,
    MIN_COILS,
    CoilsConfig,
    CoreConfig,
    LgmssSystem,
    PublishedConfig,
    load_lgmss,
)
from magsus.systems.planar_array.yaw import (
    TrackedYawModes,
    YawSweep,
    batched_system_matrix,
    sinusoid_fit,
    track_yaw_modes,
    yaw_sweep,
    yaw_system_matrices,
)

__all__ = [
    "CoilsConfig",
    "CoreConfig",
    "FIELD_NAMES",
    "LgmssSystem",
    "MAX_COILS",
    "MIN_COILS",
    "PublishedConfig",
    "load_lgmss",
    "BXZ_EQUILIBRIUM",
    "CoreParameters",
    "EquilibriumBxz",
    "G_TP3229",
    "PAPER_CORE_RTOL",
    "TABLE_A1_CORE",
    "resolve_bxz",
    "CoilCoefficients",
    "GEOMETRY_RTOL",
    "PRINTED_HALF_UNIT",
    "TABLE_GEOMETRY_TOL",
    "coefficients",
    "coil_array",
    "complete_tensor",
    "geometry_coefficients",
    "published_coefficients",
    "reference_tensor",
    "rotation_z",
    "table_geometry_check",
    "CONTROLLED",
    "Equilibrium",
    "ILL_CONDITIONED",
    "InfNormSolution",
    "LP_RTOL",
    "body_frame",
    "control_matrix",
    "equilibrium",
    "min_inf_norm_currents",
    "required_fields",
    "solve_currents",
    "uncontrolled_fields",
    "POSITION_STATES",
    "STATE_NAMES",
    "input_matrix",
    "output_matrix",
    "reduced_fields",
    "system_matrix",
    "weighting_matrix",
    "Mode",
    "eigenmodes",
    "label_mode",
    "normalize_vector",
    "plus_modes",
    "BxNull",
    "bx_null",
    "SuspensionAnalysis",
    "analyze",
    "coil_limit_verdict",
    "TrackedYawModes",
    "YawSweep",
    "batched_system_matrix",
    "sinusoid_fit",
    "track_yaw_modes",
    "yaw_sweep",
    "yaw_system_matrices",
]
