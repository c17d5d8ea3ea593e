"""Connections to the tools engineers already use: python-control state-space models
(:mod:`magsus.interop.control`), magpylib sources (:mod:`magsus.interop.magpylib`) and ROSS
bearing elements (:mod:`magsus.interop.ross`, with the optional extra ``magsus[ross]``).

These modules sit beside the systems (they convert system models and results) and import the
other tools only when called.
"""
