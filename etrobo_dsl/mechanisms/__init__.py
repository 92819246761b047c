"""Mechanism control layer (the seed's middle layer): detection, running, control.

Mechanisms never import the language layer. They take plain floats in fixed units
(mm, deg, s, % power, normalised light 0..1) and work on a :class:`Tick`.
"""
