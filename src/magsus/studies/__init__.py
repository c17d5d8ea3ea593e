"""Studies: each module or package wires the stages for one seed study and returns Result
dataclasses.

A module or package that defines ``report_section(figdir, progress) -> magsus.report.Section``
is picked up by ``magsus report``; ``REPORT_ORDER`` (int) and ``REPORT_TITLE`` (str) place and
name it. ``report_section`` is a short list of calls, one function per figure, table or block
of comparisons; the larger studies (``lgmss``, ``direct``, ``rotor``) are packages of parts
(:mod:`magsus.studies.parts`).
"""
