"""``magsus rotor``: a rotor on 1, 2 or 4 attractive magnetic bearings (Hebbale & Taylor).

Examples::

    magsus rotor --system single-magnet
    magsus rotor --system two-magnet --sweep 0:50000
    magsus rotor --system two-magnet --gains published
    magsus rotor --system four-magnet --speed 2500 --simulate 0.2 --basin 20 --json
    magsus rotor --system four-magnet --speed 2500 --unbalance 3.6e-4
"""

from __future__ import annotations

import argparse

import numpy as np

from magsus.config import read_toml, validate
from magsus.errors import ConfigError, InfeasibleError
from magsus.systems.rotor.schema import N_MAGNETS, RotorSystem, normalised_direction


def _sweep(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LO:HI in rpm, got {text!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi)):
        raise argparse.ArgumentTypeError(f"expected finite LO:HI in rpm, got {text!r}")
    if hi > MAX_RPM:
        raise argparse.ArgumentTypeError(f"the sweep's upper limit {hi:g} rpm is beyond any "
                                         f"rotor: at most {MAX_RPM:g} rpm ({_RPM_WHY})")
    return lo, hi


def _direction(text: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected V1,V2, got {text!r}") from None
    if not (np.isfinite(a) and np.isfinite(b)) or (a == 0 and b == 0):
        raise argparse.ArgumentTypeError(f"expected a finite, non-zero direction V1,V2, "
                                         f"got {text!r}")
    return normalised_direction((a, b))


MAX_BASIN = 100
"""Largest --basin grid: N x N = 10^4 transients. Measured ~12.7 s for N = 30 on two cores
(~12 ms per transient), so N = 100 takes an estimated ~2.5 min; the former cap 1000 meant
~3 h."""

MAX_RPM = 1e6
"""Largest speed, rpm (--speed and the --sweep upper limit): at 1e6 rpm the surface of even a
1 cm rotor moves at 520 m/s (the 0.15 m rotor of the paper: 7.9 km/s), beyond the bursting
speed of steel; 1e300 rpm overflows Omega^2."""
_RPM_WHY = ("at 1e6 rpm the surface of even a 1 cm rotor moves at 520 m/s, beyond the bursting "
            "speed of steel")

MAX_SIMULATE = 10.0
"""Longest --simulate time, s: the built-in closed loops settle within ~0.1 s (slowest design
pole -100 1/s) and the paper's transients last under 1.5 s; longer runs only repeat a steady state
or a limit cycle (and 1e300 s made the integrator fail, reported as "diverged")."""


def check_options(args: argparse.Namespace) -> None:
    """ConfigError for any out-of-range option, before any computation starts."""
    from magsus.parallel import default_workers

    if not np.isfinite(args.speed) or args.speed < 0:
        raise ConfigError(f"--speed must be a non-negative number of rpm, got {args.speed}")
    if args.speed > MAX_RPM:
        raise ConfigError(f"--speed {args.speed:g} rpm is beyond any rotor: at most "
                          f"{MAX_RPM:g} rpm ({_RPM_WHY})")
    if args.simulate is not None and not (np.isfinite(args.simulate) and args.simulate > 0):
        raise ConfigError(f"--simulate needs a positive, finite time in seconds, got "
                          f"{args.simulate}")
    if args.simulate is not None and args.simulate > MAX_SIMULATE:
        raise ConfigError(f"--simulate {args.simulate:g} s: at most {MAX_SIMULATE:g} s (the "
                          "built-in designs settle within ~0.1 s and the paper's transients last "
                          "under 1.5 s; a longer run only repeats a steady state or a limit "
                          "cycle)")
    if args.basin is not None and not 2 <= args.basin <= MAX_BASIN:
        raise ConfigError(f"--basin needs 2 <= N <= {MAX_BASIN} (N x N transients, ~12 ms "
                          f"each: N = {MAX_BASIN} takes minutes, N = 1000 would take hours), "
                          f"got {args.basin}")
    if args.workers is not None and args.basin is None:
        raise ConfigError("--workers sets the processes of the --basin grid; it does nothing "
                          "without --basin N")
    if args.workers is not None and args.workers < 1:
        raise ConfigError("--workers needs a positive count")
    if args.workers is not None and args.workers > default_workers():
        n = default_workers()
        raise ConfigError(f"--workers {args.workers}: this machine has {n} CPU"
                          f"{'s' if n > 1 else ''}; give at most {n}")
    if args.unbalance is not None and not (np.isfinite(args.unbalance)
                                           and args.unbalance >= 0):
        raise ConfigError(f"--unbalance needs a non-negative, finite m e in kg m, got "
                          f"{args.unbalance}")
    if args.gains == "published":
        given = [o for o, v in (("--method", args.method), ("--direction", args.direction))
                 if v is not None]
        if given:
            raise ConfigError(f"{' and '.join(given)} choose{'s' if len(given) == 1 else ''} "
                              "our pole-placement design (--gains placed); with --gains "
                              "published the printed gains are used as they are: drop "
                              f"{' and '.join(given)} or use --gains placed")


def check_system(args: argparse.Namespace, system: RotorSystem, source: str) -> None:
    """Option checks that need the system (ConfigError naming the option)."""
    r = system.rotor
    if args.unbalance is not None and r.diameter is not None:
        top = r.mass * r.diameter / 2
        if args.unbalance > top:
            raise ConfigError(
                f"--unbalance {args.unbalance:g} kg m is outside any physical range: the "
                f"unbalance m e of the {r.mass:g} kg rotor of diameter {r.diameter:g} m in "
                f"{source} is at most M D/2 = {top:.3g} kg m (its centre of mass lies inside "
                "the rotor)")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "rotor", help="rotor on attractive magnetic bearings: equilibria, Hopf and fold "
                      "with speed, transients, basins (Hebbale & Taylor)",
        description="Rotor on 1, 2 or 4 attractive electromagnets with state feedback "
                    "(Hebbale & Taylor). Speeds in rpm.")
    p.add_argument("--system", default="two-magnet",
                   help="single-magnet, two-magnet, four-magnet or a TOML file "
                        "(default two-magnet)")
    p.add_argument("--speed", type=float, default=0.0, metavar="RPM",
                   help=f"spin speed for equilibria, transient and basin (default 0, at "
                        f"most {MAX_RPM:g})")
    p.add_argument("--sweep", type=_sweep, metavar="LO:HI",
                   help="continue the central equilibrium over this speed range (rpm), "
                        "locating folds and Hopf points")
    p.add_argument("--gains", choices=("placed", "published"), default="placed",
                   help="our zero-speed pole placement (default) or the printed gains "
                        "(with an audit of the poles they really give)")
    p.add_argument("--direction", type=_direction, metavar="V1,V2",
                   help="input direction (dE_top, dE_bottom) of the y-axis design "
                        "(default 3,1)")
    p.add_argument("--method", choices=("direction", "place", "lqr"), default=None,
                   help="design method: rank-one along an input direction (default), "
                        "python-control place, or LQR")
    p.add_argument("--simulate", type=float, metavar="T",
                   help=f"simulate T seconds (at most {MAX_SIMULATE:g}) from a 10 um offset")
    p.add_argument("--basin", type=int, metavar="N",
                   help=f"domain of convergence on an N x N grid of initial (x, y), "
                        f"2 <= N <= {MAX_BASIN} (~12 ms per transient)")
    p.add_argument("--workers", type=int,
                   help="processes for the basin (default and maximum: the CPUs)")
    p.add_argument("--unbalance", type=float, metavar="KGM",
                   help="rotating unbalance m e (kg m, at most M D/2): steady orbit at "
                        "--speed")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def load(name_or_path: str) -> tuple[RotorSystem, str]:
    """The validated system and where it came from (file path or built-in name), for error
    messages (:func:`magsus.systems.rotor.schema.load_rotor_system` with the source kept)."""
    s = str(name_or_path)
    if s in N_MAGNETS:
        s = f"rotor-{s}"
    data, source = read_toml(s)
    return validate(RotorSystem, data, source), source


def _bias_currents(system: RotorSystem) -> tuple[float, float]:
    """Bias currents E0/R of the top and bottom magnets, A (eqs 17, 22)."""
    v, r = system.voltages, system.magnet.resistance
    return v[0] / r, v[1 if system.kind == "two-magnet" else 2] / r


def no_balance_reason(system: RotorSystem) -> str:
    """Why no nominal gap balances the weight: the weight M g against the net lift
    (top minus bottom magnet, App. B force of the bias currents E0/R) at the two ends of the
    gap range searched by :func:`magsus.systems.rotor.models.balance_gap` (eqs 22, 25)."""
    from dataclasses import replace

    from magsus.systems.rotor.models import Bearing
    from magsus.systems.rotor.schema import GAP_RANGE

    if system.kind == "single-magnet":
        return ("the single-magnet balance (eq 16) has no positive gap: check rotor.mass, "
                "gravity, voltages and the magnet values (SI units)")
    w = system.rotor.mass * system.gravity
    i_top, i_bot = _bias_currents(system)
    lifts = []
    with np.errstate(all="ignore"):
        model = Bearing.from_system(system, gap=1e-3)
        for g in GAP_RANGE:
            fa, _ = replace(model, gap=g).magnet_forces(np.array([g, g]),
                                                        np.array([i_top, i_bot]), 0.0)
            lifts.append(float(fa[0] - fa[1]))
    lo, hi = GAP_RANGE
    cur = f"bias currents E0/R = {i_top:.3g} A (top), {i_bot:.3g} A (bottom)"
    keys = ("check rotor.mass, gravity, voltages, magnet.turns, magnet.resistance and the "
            "lengths (SI units: kg, m, V, ohm)")
    if not all(np.isfinite(lifts)):
        return f"the magnet forces are not finite (overflow) for these values; {keys}"
    if lifts[0] < w:
        return (f"the weight M g = {w:.4g} N exceeds the largest net lift the magnets can "
                f"give, {lifts[0]:.4g} N (top minus bottom magnet at a {lo * 1e6:g} um gap, "
                f"{cur}); {keys}")
    if lifts[1] > w:
        return (f"the magnets lift {lifts[1]:.4g} N even at a {hi * 1e3:g} mm gap, more than "
                f"the weight M g = {w:.4g} N ({cur}): the rotor would need a gap beyond the "
                f"model's range; {keys}")
    return f"the lift balance has no root between {lo * 1e6:g} um and {hi * 1e3:g} mm; {keys}"


def uncontrollable_reason(system: RotorSystem, direction, method: str) -> str:
    """Why the zero-speed design model (App. A linearisation, eq 23) is not controllable
    for this system and input direction."""
    if system.kind == "single-magnet":
        return (f"the linearisation of eq 13 loses rank for these values (voltages "
                f"{list(system.voltages)} V): check them")
    v = direction if direction is not None else (system.control.input_direction_y
                                                 or (3.0, 1.0))
    i_top, i_bot = _bias_currents(system)
    if method == "direction":
        # with dI = (v1, v2) w the combination z = v2 I_top - v1 I_bot gets no input; its
        # back-emf term is ~ (v2 I_top + v1 I_bot) ydot, so z is decoupled when that vanishes
        c = v[1] * i_top + v[0] * i_bot
        if abs(c) <= 1e-6 * np.hypot(*v) * np.hypot(i_top, i_bot):
            return (f"the input direction ({v[0]:g}, {v[1]:g}) is proportional to "
                    f"(I_top, -I_bottom) = ({i_top:.4g}, {-i_bot:.4g}) A: the current "
                    "combination the input cannot reach then has no back-emf coupling to the "
                    "motion, so no gain moves its pole; choose another direction "
                    "(--direction or control.input_direction_y)")
    e = system.voltages
    if system.kind == "four-magnet" and e[1] == 0 and e[3] == 0:
        return ("the right and left magnets have no bias (voltages[1] = voltages[3] = 0): "
                "the force ~ I^2 has no first-order change with the current about I = 0, so "
                "the x axis cannot be controlled (eq 27); give them a bias voltage")
    return (f"the zero-speed linearisation (eq 23) loses rank for these values (voltages "
            f"{list(system.voltages)} V, gap {system.gap}, pole angle "
            f"{system.magnet.pole_angle_deg:g} deg, method {method}): check them")


def _analyse(analyse, system: RotorSystem, source: str, args, method: str, progress):
    """:func:`magsus.studies.rotor.analyse`, with model failures re-raised as one ConfigError
    naming the file and the physical reason."""
    try:
        return analyse(system, gains=args.gains, speed=args.speed, sweep=args.sweep,
                       simulate=args.simulate, basin=args.basin, direction=args.direction,
                       method=method, workers=args.workers, unbalance=args.unbalance,
                       progress=progress)
    except InfeasibleError as exc:
        msg = str(exc)
        if "no nominal gap balances" in msg:
            msg = f"{msg}: {no_balance_reason(system)}"
        elif "not controllable" in msg:
            msg = f"{msg}: {uncontrollable_reason(system, args.direction, method)}"
        raise ConfigError(msg, source=source) from None
    except ConfigError as exc:
        if exc.source == system.name and exc.source != source:
            raise ConfigError(exc.message, source=source, key=exc.key) from None
        raise


def _fmt_c(z) -> str:
    z = complex(z)
    return f"{z.real:.1f}" if abs(z.imag) < 1e-9 else f"{z.real:.1f}{z.imag:+.1f}j"


def run(args: argparse.Namespace, console) -> int:
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
    from rich.table import Table

    from magsus.report.build import to_json
    from magsus.studies.rotor import analyse

    check_options(args)
    system, source = load(args.system)
    check_system(args, system, source)
    method = args.method or "direction"
    long_work = bool(args.sweep or args.basin or args.simulate or args.unbalance)
    if long_work and not args.json:
        with Progress(TextColumn("{task.description}"), BarColumn(),
                      TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn(),
                      console=console, transient=True) as prog:
            tasks: dict[str, int] = {}

            def progress(stage: str, done: float, total: float) -> None:
                if stage not in tasks:
                    tasks[stage] = prog.add_task(stage, total=total)
                prog.update(tasks[stage], completed=done, total=total)

            res = _analyse(analyse, system, source, args, method, progress)
    else:
        res = _analyse(analyse, system, source, args, method, None)
    if args.json:
        console.print_json(to_json(res))
        return 0
    console.print(f"[bold]{res.system}[/bold], gains: {res.gains_source}, "
                  f"speed {res.speed_rpm:g} rpm"
                  + (f", nominal gap {res.nominal_gap * 1e3:.4f} mm" if res.nominal_gap
                     else ""))
    t = Table(title="gain matrix K (E = E0 + K X)")
    for j in range(res.gains.shape[1]):
        t.add_column(f"X{j + 1}", justify="right")
    for row in res.gains:
        t.add_row(*(f"{v:.6g}" for v in row))
    console.print(t)
    console.print("design poles:    " + ", ".join(_fmt_c(z) for z in res.design_poles))
    console.print("closed loop (design model): "
                  + ", ".join(_fmt_c(z) for z in res.closed_loop_poles))
    for n in res.notes:
        console.print(f"[yellow]note:[/yellow] {n}")
    t = Table(title=f"equilibria at {res.speed_rpm:g} rpm")
    t.add_column("#")
    t.add_column("state")
    t.add_column("stable")
    t.add_column("eigenvalues (1/s)")
    for k, e in enumerate(res.equilibria):
        t.add_row(str(k + 1), np.array2string(np.asarray(e.state), precision=4),
                  "yes" if e.stable else "no", ", ".join(_fmt_c(z) for z in e.eigenvalues))
    console.print(t)
    if args.sweep:
        for h in res.hopf:
            where = "central equilibrium" if h.after_fold == 0 else \
                f"branch after {h.after_fold} fold(s)"
            console.print(f"Hopf at {h.rpm:.3f} rpm ({where}), frequency {h.frequency:.2f} "
                          f"rad/s, first Lyapunov coefficient {h.lyapunov:.4g}: {h.kind}")
        for f in res.folds:
            console.print(f"fold at {f:.3f} rpm")
        if not res.hopf and not res.folds:
            console.print("no fold or Hopf point in the sweep")
    if res.transient is not None:
        tr = res.transient
        console.print(f"transient over {tr.t[-1]:.3g} s: {tr.outcome}, "
                      f"final y = {tr.x[1, -1]:.4e} m")
    if res.forced is not None:
        fr = res.forced
        console.print(f"unbalance {fr.unbalance:.3g} kg m ({fr.force:.3g} N): orbit "
                      f"amplitude y {fr.amplitude_y:.4e} m (linear {fr.linear_amplitude_y:.4e}"
                      f" m), x {fr.amplitude_x:.4e} m, {fr.outcome}")
    if res.basin is not None:
        console.print(f"basin: {res.basin.converged_fraction * 100:.1f} % of the "
                      f"{res.basin.outcome.size} initial offsets converge")
    return 0
