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

Parameter symbols (names as in ``linveh.models.default_params("truck")``):
``m_body, I_pitch, I_roll, m_axle_front, m_axle_rear, I_axle_front, I_axle_rear,
k_susp_front, k_susp_rear, c_susp_front, c_susp_rear, k_tire, c_tire,
s_front, s_rear, a, b, tire_half_track, g``.
"""

import sympy as sp

from .elements import System, G_SYMBOL

P = dict(zip(
    "m_body I_pitch I_roll m_axle_front m_axle_rear I_axle_front I_axle_rear "
    "k_susp_front k_susp_rear c_susp_front c_susp_rear k_tire c_tire s_front s_rear a b "
    "tire_half_track".split(),
    sp.symbols("m_body I_pitch I_roll m_axle_front m_axle_rear I_axle_front I_axle_rear "
               "k_susp_front k_susp_rear c_susp_front c_susp_rear k_tire c_tire s_front s_rear a b "
               "tire_half_track", positive=True)))
P["g"] = G_SYMBOL

#: (name, axle, side sign) of the four corners, in linveh's order.
CORNERS = (("fl", "front", +1), ("fr", "front", -1), ("rl", "rear", +1), ("rr", "rear", -1))


def build_truck(name="truck"):
    """The truck as a :class:`symbolic.elements.System` (not yet derived).

    Returns
    -------
    system : System
    bodies : dict
        ``{"body": Body, "front": Body, "rear": Body}``, for users who add
        elements (see ``examples/add_degree_of_freedom.py``).
    """
    p = P
    s = System(name)
    z_b = s.coord("z_b", "in")
    th = s.coord("theta_b", "rad")
    ph = s.coord("phi_b", "rad")
    z_f = s.coord("z_f", "in")
    ph_f = s.coord("phi_f", "rad")
    z_r = s.coord("z_r", "in")
    ph_r = s.coord("phi_r", "rad")
    body = s.body("body", p["m_body"], z=z_b, pitch=th, roll=ph, I_pitch=p["I_pitch"], I_roll=p["I_roll"])
    front = s.body("front_axle", p["m_axle_front"], z=z_f, roll=ph_f, I_roll=p["I_axle_front"])
    rear = s.body("rear_axle", p["m_axle_rear"], z=z_r, roll=ph_r, I_roll=p["I_axle_rear"])
    axle = {"front": (front, p["a"], p["s_front"], p["k_susp_front"], p["c_susp_front"], 0),
            "rear": (rear, -p["b"], p["s_rear"], p["k_susp_rear"], p["c_susp_rear"], p["a"] + p["b"])}
    for corner, which, side in CORNERS:
        ax, x, sy, k, c, _ = axle[which]
        s.spring_damper(corner, k, c, wheel_side=ax.point(0, side * sy), body_side=body.point(x, side * sy))
    for corner, which, side in CORNERS:
        ax, _, _, _, _, x_behind = axle[which]
        yt = side * p["tire_half_track"]
        s.tire(corner, p["k_tire"], p["c_tire"], ax.point(0, yt), x=x_behind, y=yt)
    s.output("bounce", z_b, "g", 1 / p["g"])
    s.output("pitch", th, "rad/s^2", 1)
    s.output("roll", ph, "rad/s^2", 1)
    return s, {"body": body, "front": front, "rear": rear}


def derive():
    """Derived matrices of the truck (:class:`symbolic.elements.Derived`)."""
    return build_truck()[0].derive()
