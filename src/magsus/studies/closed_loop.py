"""Report section: the closed loop of the symmetric 8-pole bearing in SI (beyond the
references).

The built-in ``bearing-sym8-si`` (App. A's layout with dimensions, an NSNS bias, the bias
linearization and a PID controller) in closed loop: margins, sensitivity and ISO 14839-3 zone,
Bode, Nyquist and sensitivity plots, dynamic stiffness and damping, the largest step load
(nonlinear simulation against the linear loop) and the recovery from each of the 11 unique
coil-failure cases of App. A with the fault-tolerant W switched in after a detection delay
(:func:`magsus.report.closed_loop.closed_loop_section`; about 15 s).
"""

from __future__ import annotations

from pathlib import Path

REPORT_ORDER = 60
REPORT_TITLE = "Closed loop: the symmetric 8-pole bearing in SI (beyond the references)"

SYSTEM = "bearing-sym8-si"
"""The built-in bearing of the section."""


def report_section(figdir: Path, progress=None):
    """The section of :data:`SYSTEM`."""
    from magsus.report.closed_loop import closed_loop_section
    from magsus.systems.radial_bearing import RadialBearing

    return closed_loop_section(
        RadialBearing.load(SYSTEM), figdir, title=REPORT_TITLE, progress=progress
    )
