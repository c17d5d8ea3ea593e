"""The Magnetic Stereotaxis System and other stereotaxis helmets (Meeker 1996, section 10.2):
one home for the system kind ``"stereotaxis-helmet"``.

==============  ================================================================================
module          what it holds
==============  ================================================================================
``schema``      the file format (Table 10.1 coil pairs or a ``[[coil]]`` list), ``load_mss``
``model``       ``B[p]`` and ``D_j[p]`` (eqs 4.5-4.7) and :func:`solve` for one point and force
``tables``      Tables 10.3-10.5: the Table 10.2 cases in the three skid modes
``workspace``   current per newton over directions at a point and over slices of the region
``statistics``  singular and ill-conditioned fractions and current quantiles of a helmet
==============  ================================================================================

Points are in metres in the Python API except where a name ends in ``_cm`` (the dissertation's
unit, kept for :func:`solve` and the maps that reproduce its tables and figures).
"""

from magsus.systems.stereotaxis.analysis import (
    analyze,
)
from magsus.systems.stereotaxis.model import (
    check_point,
    dipole_matrices,
    parse_skid,
    solve,
)
from magsus.systems.stereotaxis.schema import (
    ALPHA_MIN_MAX,
    COIL_ORDER,
    SEED_MOMENT_RANGE,
    CoilPair,
    HelmetCoil,
    MSSSystem,
    Pairs,
    Region,
    Winding,
    load_mss,
)
from magsus.systems.stereotaxis.statistics import (
    ILL_CONDITIONED_RATIO,
    HelmetStats,
    helmet_statistics,
    random_cases,
)
from magsus.systems.stereotaxis.tables import (
    PUBLISHED,
    TableSet,
    sign_matched,
    table_data,
    tables,
)
from magsus.systems.stereotaxis.workspace import (
    DirectionMap,
    WorkspaceSlice,
    direction_map,
    generic_directions,
    workspace_slice,
)

__all__ = [
    "ALPHA_MIN_MAX",
    "COIL_ORDER",
    "CoilPair",
    "HelmetCoil",
    "MSSSystem",
    "Pairs",
    "Region",
    "SEED_MOMENT_RANGE",
    "Winding",
    "load_mss",
    "check_point",
    "dipole_matrices",
    "parse_skid",
    "solve",
    "PUBLISHED",
    "TableSet",
    "sign_matched",
    "table_data",
    "tables",
    "DirectionMap",
    "WorkspaceSlice",
    "direction_map",
    "generic_directions",
    "workspace_slice",
    "HelmetStats",
    "ILL_CONDITIONED_RATIO",
    "helmet_statistics",
    "random_cases",
    "analyze",
]
