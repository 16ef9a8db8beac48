"""Single-wheel trailer, 2 degrees of freedom (NASA CR-1399, Appendix D-2, Table D-3).

The trailer body is a rigid beam hinged at a fixed hitch ``hitch_arm`` = 180 in
ahead of its c.g. (Appendix D: "the hitch point ... was taken as fixed";
Table E-2 listing: "180 IN. IS THE LENGTH OF BOOM FROM TRAILER BED CG. TO HITCH
POINT"). Its coordinate is the c.g. height ``z_b``; the body's rotation about
the hitch is the constraint ``pitch = -z_b / hitch_arm`` (nose-up convention:
with the hitch fixed, the c.g. rises when the nose goes down). The trailer pitch
*output* follows ARCHITECTURE.md: ``pitch = z_b'' / hitch_arm`` (rad/s^2,
positive when the c.g. accelerates up).

Kinetic energy: ``1/2 (m_body + I_body/hitch_arm^2) z_b'^2 + 1/2 m_wheel z_w'^2``.
Table D-3 gives one sprung mass (1.63 lb*s^2/in) and no pitch inertia; the MIMIC
listing (Table E-2) uses the effective mass EFFM = 1/(MB + IB/180^2). linveh
takes Table D-3's 1.63 as ``m_body`` with ``I_body`` = 0 by default, i.e. 1.63
is the effective mass at the c.g.; a user can give I_body > 0 (then the
effective mass grows by I_body/180^2).

The model is the shipped description ``linveh/vehicles/data/trailer.toml``; this module
builds its :class:`~symbolic.elements.System` with :func:`symbolic.description.build_system`.

The c.g. is directly above the tire, so the suspension (trailing arm, modelled
as a vertical spring-damper) and the tire act at the c.g. line; the hitch takes
no static load.
"""

from linveh.vehicles.shipped import shipped_description

from .description import build_system, parameter_symbols

#: The shipped description (``linveh/vehicles/data/trailer.toml``) this module builds from.
DESCRIPTION = shipped_description("trailer")

#: Parameter symbols by name (with ``g``), as the description declares them (positive).
P = parameter_symbols(DESCRIPTION)


def build_trailer(name="trailer"):
    """The trailer as a :class:`symbolic.elements.System` (not yet derived), built from its description."""
    s, bodies = build_system(DESCRIPTION)
    s.name = name
    return s, {"body": bodies["body"], "wheel": bodies["wheel"]}


def derive():
    """Derived matrices of the trailer (:class:`symbolic.elements.Derived`)."""
    return build_trailer()[0].derive()
