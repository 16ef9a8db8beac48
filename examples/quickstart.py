"""Quick start: the seed's linear prediction, a nonlinear run and a diagnosis, in a minute.

Run: ``python examples/quickstart.py``
"""
import linveh
from linveh import terrain
from linveh.workbench import VehicleModel
from linveh.io import seed_measurements


def main():
    # Appendix D: linear random response (C in ft, speed in mph -> RMS in g, rad/s^2)
    print("trailer, soft course, 3 mph:", linveh.predict_rms(0.000232, 3.0, vehicle="trailer"))
    print("truck, hard course, 3 and 6 mph:", linveh.predict_rms(0.000014, [3.0, 6.0], vehicle="truck"))
    print(linveh.modal_table("truck").table())

    # Appendix A: the seed's surveyed soft centre lane and its roughness
    p = terrain.seed_profile("soft", "center")
    print("soft centre lane:", terrain.roughness(p))

    # Appendix E: nonlinear simulation with tire lift-off and the dynamic soil model
    resp = linveh.simulate("trailer", 3.0, p, soil="seed", duration_s=20.0)
    print("simulated RMS on the surveyed soft lane with soil:", resp.rms())

    # Workbench: a model with an added effect, and the diagnosis of the seed's field RMS (Table C-1)
    m = VehicleModel("trailer").with_effect("suspension_friction", friction_lb=30.0)
    print("effects:", [e.name for e, _ in m.effects])
    d = linveh.diagnose(seed_measurements("trailer"), progress=False)
    print(d.report())


if __name__ == "__main__":
    main()
