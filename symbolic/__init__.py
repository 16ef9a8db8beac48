"""Symbolic derivations of linveh's vehicle models (the only package that imports sympy).

``symbolic.elements`` holds the building blocks (rigid bodies on small-angle
kinematics, spring-damper elements, tires, outputs) and the Lagrange derivation;
``symbolic.description`` turns a vehicle description (:mod:`linveh.vehicles`) into such a
system; ``symbolic.truck`` and ``symbolic.trailer`` build the vehicles of NASA CR-1399
Appendix D from their shipped descriptions and ``symbolic.coupled`` ties them together;
``python -m symbolic.generate`` writes ``linveh/_generated.py`` (plain numpy, imported by
:mod:`linveh.models`). The package is installed with linveh: :mod:`linveh.vehicles.derive`
uses it at run time for a user's description.
"""
