"""Radial magnetic bearings and other reluctance actuators (Meeker 1996 ch. 3, 5-9, App. A):
one home for the system kind ``"radial-bearing"``.

====================  =======================================================================
module                what it holds
====================  =======================================================================
``schema``            the file format ([[poles]] with angles or gap gradients), ``load_actuator``
``model``             :class:`RadialBearing`: circuit, stator, bias; M_j, V, V_s, L, symmetry
``analysis``          the standard analysis: M_j, realizability, a bias linearization W, inductance
``faults``            fault tolerance: the load-capacity-optimal W of every failure map
``direct``            power-optimal (direct) current laws, saturation, look-up tables
``closed_loop``       the bearing axis loop: poles, margins, ISO 14839-3 zone, dynamic stiffness
``simulation``        nonlinear time simulation: exact force, amplifier, sensor, coil failures
``fault_recovery``    the SI fault-tolerant law of a map, fault-case recovery, step-load limit
====================  =======================================================================
"""

from magsus.systems.radial_bearing.analysis import (
    UNIT_SCALE,
    W_RESIDUAL_TOL,
    BearingAnalysis,
    analyze_bearing,
    check_failed_coils,
    judge_W,
)
from magsus.systems.radial_bearing.direct import (
    POWER_FLUX_COLUMNS,
    PRINTED_SATURATION_FORCE,
    DirectAnalysis,
    bearing_setup,
    bias_law_currents,
    direct_analysis,
    directions_with_poles,
    limit_label,
    load_capacity_vs_bias,
    max_force_hard,
    peak_flux_at_unit_force,
    power_and_flux,
    power_flux_rows,
    sector_symmetry,
)
from magsus.systems.radial_bearing.faults import (
    IRON_WIDTH_RANGE,
    MAX_FAULT_MAPS,
    MAX_FAULT_POLES,
    case_dict,
    check_fault_bearing,
    check_iron_width,
    check_workers,
    failed_map_result,
    fault_table,
    search_options,
)
from magsus.systems.radial_bearing.model import (
    BIAS_SCHEMES,
    RadialBearing,
    load_bearing,
    sym8_model,
)
from magsus.systems.radial_bearing.schema import (
    MAX_ANGLE_DEG,
    MAX_GAP_GRADIENT,
    MAX_POLES,
    MIN_POLE_SEPARATION_DEG,
    PoleModel,
    ReluctanceActuatorModel,
    load_actuator,
)

__all__ = [
    "MAX_ANGLE_DEG",
    "MAX_GAP_GRADIENT",
    "MAX_POLES",
    "MIN_POLE_SEPARATION_DEG",
    "PoleModel",
    "ReluctanceActuatorModel",
    "load_actuator",
    "BIAS_SCHEMES",
    "RadialBearing",
    "load_bearing",
    "sym8_model",
    "BearingAnalysis",
    "UNIT_SCALE",
    "W_RESIDUAL_TOL",
    "analyze_bearing",
    "check_failed_coils",
    "judge_W",
    "IRON_WIDTH_RANGE",
    "MAX_FAULT_MAPS",
    "MAX_FAULT_POLES",
    "case_dict",
    "check_fault_bearing",
    "check_iron_width",
    "check_workers",
    "failed_map_result",
    "fault_table",
    "search_options",
    "DirectAnalysis",
    "POWER_FLUX_COLUMNS",
    "PRINTED_SATURATION_FORCE",
    "bearing_setup",
    "bias_law_currents",
    "direct_analysis",
    "directions_with_poles",
    "limit_label",
    "load_capacity_vs_bias",
    "max_force_hard",
    "peak_flux_at_unit_force",
    "power_and_flux",
    "power_flux_rows",
    "sector_symmetry",
]
