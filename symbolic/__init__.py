"""Symbolic derivations of linveh's vehicle models (the only package that imports sympy).

``symbolic.elements`` holds the building blocks (rigid bodies on small-angle
kinematics, spring-damper elements, tires, outputs) and the Lagrange derivation;
``symbolic.truck``, ``symbolic.trailer`` and ``symbolic.coupled`` describe the
vehicles of NASA CR-1399 Appendix D; ``python -m symbolic.generate`` writes
``linveh/_generated.py`` (plain numpy, imported by :mod:`linveh.models`).

Run from the repository root (``/work/main``) so that ``symbolic`` is importable.
"""
