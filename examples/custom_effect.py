"""Write your own effect in one file: a seat/cab mount that stiffens the truck's suspension.

Subclass :class:`linveh.workbench.Effect`, give it a ``name``, the kinds of data
that can reveal it, what it needs of a vehicle (``requires``: features such as
``"two_tracks"``; nothing here, so it applies to every vehicle, a user's description
included) and bounded parameters, override
the hooks its physics needs, and register it. It then composes with the
catalog's effects and takes part in :func:`linveh.workbench.diagnosis.diagnose`.

Run: ``python examples/custom_effect.py``
"""

import numpy as np

from linveh.workbench import Effect, VehicleModel, register
from linveh.params import Parameter, ParameterSet


@register
class StiffSuspension(Effect):
    """Suspension rate multiplied by a factor (e.g. leaf-spring wind-up, a wrong Table D-1 value).

    Physics: k_susp -> factor·k_susp on every suspension element (a linear change of
    the structure). Source: a user's hypothesis. Revealed by: ride/psd/rms data
    (body-mode frequency) and shake tests.
    """

    name = "stiff_suspension"
    reveals = ("psd", "ride", "rms", "shake")
    requires = ()                       # any vehicle; e.g. ("two_tracks",) for a left/right effect
    log_params = ("factor",)

    def params(self):
        return ParameterSet([Parameter("factor", 1.0, "", "user", min=0.5, max=3.0, vary=True,
                                       description="multiplier on the suspension rates")], name=self.name)

    def neutral(self):
        return {"factor": 1.0}

    def modify_structure(self, struct, p):
        from dataclasses import replace
        return replace(struct, k_susp=np.asarray(struct.k_susp, float) * p["factor"])


def main():
    hard = {"C_ft": 1.4e-5, "soil": None}
    base = VehicleModel("trailer")
    stiff = base.with_effect("stiff_suspension", factor=1.5).with_effect("tire_envelopment", length_in=6.0)
    print(stiff)
    print(stiff.parameters.table())
    for name, m in (("base", base), ("stiff + envelopment", stiff)):
        r = m.predict_rms(hard, 3.0)
        print(f"{name:>22}: " + ", ".join(f"{k} {v:.4f}" for k, v in r.items()))
    return stiff


if __name__ == "__main__":
    main()
