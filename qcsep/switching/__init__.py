"""The exact switching engine of the quarter car (eqs. 1-3): one model, one rule set.

:mod:`qcsep.switching.model` is the state-space form every engine propagates (the periodic
propagator of :mod:`qcsep.nonlinear`, the atlas lanes, the road propagator of
:func:`qcsep.simulate_road`). The public functions stay importable from :mod:`qcsep`.
"""
