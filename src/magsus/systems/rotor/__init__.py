"""A conducting rotor on 1, 2 or 4 attractive electromagnets with state feedback (Hebbale &
Taylor): one home for the system kind ``"rotor"``.

=================  ============================================================================
module             what it holds
=================  ============================================================================
``schema``         the file format (rotor, magnet, eddy, control) and ``load_rotor_system``
``electromagnet``  the magnetic circuit of one electromagnet (App. A)
``eddy``           eddy-current lift and drag of the spinning rotor (App. B)
``models``         the single-magnet model and the 2/4-magnet bearing (equations of motion)
``design``         pole placement, LQR and the audit of the printed gains
``dynamics``       equilibria, continuation in speed, Hopf and fold, the limit-cycle check
``transients``     transients, basins of attraction and the forced response to an unbalance
``analysis``       the standard analysis :func:`analyze` and its input checks
=================  ============================================================================
"""

from magsus.systems.rotor.analysis import (
    SINGLE_STATE_SCALE,
    RotorAnalysis,
    analyze,
    bearing_model,
    fmt_poles,
    linearization,
)
from magsus.systems.rotor.checks import (
    MAX_BASIN,
    MAX_RPM,
    MAX_SIMULATE,
    check_request,
    check_unbalance,
    no_balance_reason,
    uncontrollable_reason,
)
from magsus.systems.rotor.schema import (
    DIRECTION_SCALE,
    GAP_RANGE,
    INPUT_NAMES,
    MAX_HARMONICS,
    MAX_POLE,
    MIN_POLE_RATE,
    N_MAGNETS,
    N_STATES,
    ControlSpec,
    EddySpec,
    MagnetSpec,
    RotorSpec,
    RotorSystem,
    load_rotor_system,
    normalised_direction,
)

__all__ = [
    "ControlSpec",
    "DIRECTION_SCALE",
    "EddySpec",
    "GAP_RANGE",
    "INPUT_NAMES",
    "MAX_HARMONICS",
    "MAX_POLE",
    "MIN_POLE_RATE",
    "MagnetSpec",
    "N_MAGNETS",
    "N_STATES",
    "RotorSpec",
    "RotorSystem",
    "load_rotor_system",
    "normalised_direction",
    "MAX_BASIN",
    "MAX_RPM",
    "MAX_SIMULATE",
    "check_request",
    "check_unbalance",
    "no_balance_reason",
    "uncontrollable_reason",
    "RotorAnalysis",
    "SINGLE_STATE_SCALE",
    "analyze",
    "bearing_model",
    "fmt_poles",
    "linearization",
]
