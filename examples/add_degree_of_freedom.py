"""Add a degree of freedom to the M37 model in symbolic/ and get a new linveh model.

The example puts a driver's seat (mass m_seat on a seat spring k_seat and
damper c_seat, attached to the body x_seat inches ahead of its c.g. on the
centre line) on the truck of :mod:`symbolic.truck`. The steps are the same for
any new body or force element:

1. build the sympy system (``build_truck`` returns it and its bodies),
2. add coordinates, bodies, spring-dampers and outputs,
3. derive (Lagrange) and compile the generated numpy function,
4. give it a ParameterSet (the truck's plus the new parameters) and build the
   VehicleStructure, state-space model and modal table with linveh.

To use such a vehicle in every analysis, do not edit the package: write it as a
vehicle description (a .toml or .json file, or a ``linveh.vehicles.VehicleBuilder``)
and pass it as the vehicle, ``get_vehicle("my_truck.toml")`` in Python or
``--vehicle my_truck.toml`` on the command line; linveh derives and caches its
code. ``examples/any_vehicle.py`` does it end to end, and the shipped
``three_axle_truck`` (``linveh/vehicles/data/three_axle_truck.toml``) is a truck
with a driver's seat written that way.

Run from the repository root::

    python examples/add_degree_of_freedom.py
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))   # make `symbolic` importable

import numpy as np
import sympy as sp

from symbolic.elements import G_SYMBOL
from symbolic.generate import compile_function, function_source
from symbolic.truck import build_truck

import linveh.models as lm
from linveh.params import Parameter
from linveh.transfer import elevation_response


def build_truck_with_seat():
    """The 8-dof truck-with-seat system (sympy), derived."""
    s, bodies = build_truck("truck_seat")
    z_s = s.coord("z_s", "in")                                # 1. a new coordinate
    m_s, k_s, c_s, x_s = sp.symbols("m_seat k_seat c_seat x_seat", positive=True)
    seat = s.body("seat", m_s, z=z_s)                          # 2. a new body ...
    # ... and a new force element: compression = body point (the "wheel side") minus seat
    s.spring_damper("seat", k_s, c_s, wheel_side=bodies["body"].point(x_s, 0), body_side=seat.point())
    s.output("seat", z_s, "g", 1 / G_SYMBOL)                   # a new acceleration channel (g)
    return s.derive()


def main():
    d = build_truck_with_seat()
    print("derived stiffness row of the seat:", list(d.K.row(-1)))
    fn = compile_function(d, "truck_seat")                     # 3. numpy function
    ps = lm.default_params("truck").add(                       # 4. parameters (values are illustrative)
        Parameter("m_seat", 200.0 / 386.09, "lb*s^2/in", "example: 200 lb driver and seat"),
        Parameter("k_seat", 250.0, "lb/in", "example"),
        Parameter("c_seat", 6.0, "lb*s/in", "example"),
        Parameter("x_seat", 30.0, "in", "example: seat 30 in ahead of the body c.g."))
    st = lm.structure_from_matrices("truck_seat", fn(ps.values()), ps)
    sys_ = lm.state_space(st)
    lm.check_model(st)                                         # conformance: shapes, names, units, stability
    print(f"check_model passed: {st.n} dofs, inputs {list(sys_.input_labels)}")
    print(lm.modal_table(st).table())
    f = np.array([1.0, 1.5, 3.0, 8.0])
    H = elevation_response(sys_, f, outputs=["bounce", "seat"], tires=["fl"])
    for fi, hb, hs in zip(f, np.abs(H[0, 0]), np.abs(H[1, 0])):
        print(f"{fi:4.1f} Hz: body bounce {hb:.4f} g/in, seat {hs:.4f} g/in (front-left tire input)")
    print(f"generated source: {len(function_source(d).splitlines())} lines")


if __name__ == "__main__":
    main()
