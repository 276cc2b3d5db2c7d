"""Figures in one house style: ``style`` (the look, creating and saving figures), ``paper``
(Figs 1-7), ``studies`` (the method studies), ``deep`` (Fig 8), ``nonlinear`` (Figs 9 and 11
and the Hertz column's work-precision chart) and ``validity`` (Fig 10). Every function takes
data, not files, and importing these modules changes no global state: the style is applied
per figure through ``matplotlib.pyplot.rc_context``, and the backend is the caller's choice.
"""
