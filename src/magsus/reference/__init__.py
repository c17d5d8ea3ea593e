"""Published values of the three source documents, each transcribed once, with its source.

One module per document:

``tp3229``          Groom & Britcher (1992), NASA TP-3229: planar-array magnetic suspension
``meeker1996``      Meeker (1996), PhD dissertation: quadratic magnetic actuators, fault-tolerant
                    bearings, direct-optimal current laws, the Magnetic Stereotaxis System
``hebbale_taylor``  Hebbale & Taylor: nonlinear dynamics of attractive magnetic bearings

Every constant names where it is printed (equation, table, section or appendix, and the line
range of the plain-text seed, for ``sed -n START,ENDp``) and says what was repaired where the
print is damaged; a repaired value is kept beside the printed one. Names start with the place
of print where the document numbers it (``EQ_3_21``, ``TABLE_10_3``, ``SEC_9_2_...``,
``APP_A_1_...``); Hebbale & Taylor numbers no sections, so its text values are named after the
bearing (``SINGLE_``, ``TWO_``, ``FOUR_``).

Only ``magsus.studies``, ``magsus.systems``, the tests and the benchmarks import this package:
the engines (``magsus.fields``, ``magsus.actuators``, ``magsus.inverse``, ``magsus.dynamics``,
``magsus.geometry``) know no published values. Input data of the built-in systems (per-coil
tables, geometry, published gain matrices) live in ``magsus/data/*.toml``.
"""
