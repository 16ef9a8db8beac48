"""M37 truck, 7 degrees of freedom (NASA CR-1399, Appendix D, Figure D-2, Table D-1).

Three rigid bodies: the sprung body (bounce ``z_b``, pitch ``theta_b`` nose up,
roll ``phi_b`` left side up, about its c.g.) and the front and rear solid axles
(bounce ``z_f``/``z_r``, roll ``phi_f``/``phi_r`` about their own c.g., which lie
directly below the body points at x = +a and x = -b). Four suspension
spring-dampers join each axle to the body at y = +-s_front (front) and
+-s_rear (rear) (Table D-1 "distance from vehicle centerline to ... suspension
attachment"); four point-contact tires join the axles to the road at
y = +-tire_half_track.

Choice (not in Table D-1): ``tire_half_track`` = 31 in (a 62 in tread; see
``linveh.models.default_params``). Table D-1 gives one shock-absorber value for
front and rear; linveh keeps separate symbols ``c_susp_front``/``c_susp_rear``.

The model is the shipped description ``linveh/vehicles/data/truck.toml`` (bodies, suspensions,
tires, outputs and parameters); this module builds its :class:`~symbolic.elements.System` with
:func:`symbolic.description.build_system`. Parameter symbols (names as in
``linveh.models.default_params("truck")``):
``m_body, I_pitch, I_roll, m_axle_front, m_axle_rear, I_axle_front, I_axle_rear,
k_susp_front, k_susp_rear, c_susp_front, c_susp_rear, k_tire, c_tire,
s_front, s_rear, a, b, tire_half_track, g``.
"""

from linveh.vehicles.shipped import shipped_description

from .description import build_system, parameter_symbols

#: The shipped description (``linveh/vehicles/data/truck.toml``) this module builds from.
DESCRIPTION = shipped_description("truck")

#: Parameter symbols by name (with ``g``), as the description declares them (positive).
P = parameter_symbols(DESCRIPTION)

def build_truck(name="truck"):
    """The truck as a :class:`symbolic.elements.System` (not yet derived), built from its description.

    Returns
    -------
    system : System
    bodies : dict
        ``{"body": Body, "front": Body, "rear": Body}``, for users who add
        elements (see ``examples/add_degree_of_freedom.py``).
    """
    s, bodies = build_system(DESCRIPTION)
    s.name = name
    return s, {"body": bodies["body"], "front": bodies["front_axle"], "rear": bodies["rear_axle"]}


def derive():
    """Derived matrices of the truck (:class:`symbolic.elements.Derived`)."""
    return build_truck()[0].derive()
