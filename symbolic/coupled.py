"""Truck and trailer tied together by the tow arm (Appendix D coupling check).

Appendix D: "Initial computer runs were made with the truck and trailer tied
together ... This coupling effect showed less than 1% change in predicted
values". linveh's coupled model joins :mod:`symbolic.truck` (7 dof) and the
trailer (body c.g. height ``z_tb``, wheel ``z_tw``) by a pin hinge at the end of
a rigid tow arm:

* the hitch (pintle) is a point of the truck body on its centre line,
  ``hitch_behind_rear_axle`` = 40 in behind the rear axle (choice: the M37
  pintle hook sits roughly at the rear bumper, about 40 in behind the rear axle
  of the 112 in wheelbase chassis; the number is not in the seed; the coupling
  grows with it through the truck's pitch motion at the hitch);
* the trailer body's nose-up pitch is the hinge constraint
  ``(z_hitch - z_tb) / trailer_hitch_arm`` (rigid 180 in arm: hitch vertical
  motion is imposed on the trailer nose, no tow-arm bending), so the hinge
  transmits vertical force but no moment;
* the trailer tire runs on its own lane (the seed's "trailer" trace), its own input.

Trailer parameters carry the prefix ``trailer_`` (e.g. ``trailer_k_tire``).
The trailer body's c.g. lies above its tire, so the hitch takes no static load,
as in the seed (13.5 lb before the ballast was placed).
"""

import sympy as sp

from .elements import G_SYMBOL
from .truck import P as TP, build_truck

TRAILER_NAMES = "m_body m_wheel I_body k_susp c_susp k_tire c_tire hitch_arm".split()
P = {f"trailer_{n}": sp.Symbol(f"trailer_{n}", positive=True) for n in TRAILER_NAMES}
P["hitch_behind_rear_axle"] = sp.Symbol("hitch_behind_rear_axle", positive=True)


def build_coupled(name="truck_trailer"):
    """Truck + trailer :class:`symbolic.elements.System` (9 coordinates)."""
    s, bodies = build_truck(name)
    # rename the truck outputs
    s.outputs = {f"truck_{k}": v for k, v in s.outputs.items()}
    p = P
    z_tb = s.coord("z_tb", "in")
    z_tw = s.coord("z_tw", "in")
    z_hitch = bodies["body"].point(-(TP["b"] + p["hitch_behind_rear_axle"]), 0)
    L = p["trailer_hitch_arm"]
    tbody = s.body("trailer_body", p["trailer_m_body"], z=z_tb, pitch=(z_hitch - z_tb) / L,
                   I_pitch=p["trailer_I_body"])
    twheel = s.body("trailer_wheel", p["trailer_m_wheel"], z=z_tw)
    s.spring_damper("trailer_susp", p["trailer_k_susp"], p["trailer_c_susp"], twheel.point(), tbody.point())
    # the trailer tire is below the trailer c.g.: a + b + hitch_behind_rear_axle + hitch_arm
    # behind the truck's front axle, on its own lane (y = 0)
    s.tire("trailer", p["trailer_k_tire"], p["trailer_c_tire"], twheel.point(),
           x=TP["a"] + TP["b"] + p["hitch_behind_rear_axle"] + L, y=0)
    s.output("trailer_bounce", z_tb, "g", 1 / G_SYMBOL)
    s.output("trailer_pitch", z_tb - z_hitch, "rad/s^2", 1 / L)
    s.output("trailer_wheel", z_tw, "g", 1 / G_SYMBOL)
    return s, {**bodies, "trailer_body": tbody, "trailer_wheel": twheel}


def derive():
    """Derived matrices of the coupled truck + trailer."""
    return build_coupled()[0].derive()
