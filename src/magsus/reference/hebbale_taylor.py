"""Values published by Hebbale & Taylor, "Nonlinear dynamics of attractive magnetic bearings".

Seed: ``/work/shared/seeds/003_778e4b9a4c121dea.txt`` (line numbers for ``sed -n``). The paper
numbers no sections, so text values are named after the bearing (``SINGLE_``, ``TWO_``,
``FOUR_``) and tables by number. The parameters and the gain matrices of Tables 1-3 are the
input of the built-in systems ``magsus/data/rotor-*.toml`` (``published_gains``); the Table 1
gains are repeated here because the tests compare our pole placement against them.
"""

# ---------------------------------------------------------------- single magnet
# lines 160-211, Table 1 at 454-475
SINGLE_X0 = 0.001  # m, "positive slope at x0 = 0.001" (line 168)
TABLE_1_GAINS = (261013.13, 1486.86, -92.44)  # Table 1 (line 473): V/m, V s/m, V/A
TABLE_1_POLES = (-1000.0, -100 + 100j, -100 - 100j)  # Table 1 heading (line 471)

# ---------------------------------------------------------------- two magnets
# lines 212-249, Table 2 at 476-506
TABLE_2_POLES = (-1000.0, -1000.0, -100 + 100j, -100 - 100j)  # lines 232, 244; Table 2
TWO_N_EQUILIBRIA = 3  # "there are 3 equilibrium points" (line 236)
TWO_OUTER_EQUILIBRIA = (4.4e-4, -8.4e-4)  # m, "y ~ 4.4e-4 and y ~ -8.4e-4" (line 236)
TWO_HOPF_RPM = 40406.0  # Hopf (flutter) at 40406 rpm (line 246)
TWO_HOPF_KIND = "supercritical"  # stable limit cycle (line 246, BIFOR2)
TWO_FOLD_RPM = 47000.0  # central and lower points coalesce (lines 240, 248)

# ---------------------------------------------------------------- four magnets
# lines 250-289, Table 3 at 507-560
FOUR_N_EQUILIBRIA = 9  # "3^2 equilibrium points", "all 9 points" (lines 272-274)
FOUR_HOPF_RPM = 9306.0  # Hopf of the central point (line 282)
FOUR_HOPF_KIND = "subcritical"  # "an unstable limit cycle will enclose" (line 284)
FOUR_COALESCENCE_RPM = 15000.0  # "At about 15,000 rpm points 3 and 9 coalesce" (line 274)
FOUR_TRANSIENT_RPM = 2500.0  # Fig. 11 transients, domain of convergence (line 286)
#: Fig. 11 (line 286): of the three transients at 2500 rpm "Two converge to the equilibrium
#: point and one diverges".
FOUR_TRANSIENT_OUTCOMES = ("converged", "converged", "diverged")

# ---------------------------------------------------------------- Appendix B, conclusion
LIFT_LOSS_12500 = 0.30  # "loss of lift is about 30% at 12500 rpm" (line 294)
HARMONIC_STEP_CHANGE = 0.03  # "approximately 3% change ... 10 to 25 or 25 to 50" (429)
DEFAULT_HARMONICS = 25  # "25 terms were used in all the calculations" (line 429)

# ---------------------------------------------------------------- derived, never printed
# The nominal gap Delta of the 2/4-magnet bearings is not printed; derived in issue 7 and
# kept here so that the report and the tests compare against one value.
DELTA_BALANCE = 1.000e-3  # m, zero-speed Appendix-B lift balance
DELTA_CIRCUIT = 1.064e-3  # m, Appendix A with cos(theta)
