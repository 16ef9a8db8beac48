"""Hitch coupling: the towing truck's rear motion reaches the trailer through the tow arm.

Physics
-------
The seed's trailer model pivots about a *fixed* hitch 180 in ahead of its c.g.,
so its pitch is bounce/180 in (Appendix D). In the field the hitch rode on the
truck's rear (a pintle about 40 in behind the truck's rear axle, as in
``symbolic/coupled.py``), and the measured trailer pitch was computed "through
translational motions of the hitch and c.g." with "the rigid body assumption ...
not as valid ... due to the bending of the long tow arm" (Appendix C). With a
hitch vertical acceleration a_h the measured pitch is

    pitch = (a_cg − a_h) / 180 in,

while the body c.g. and wheel are barely moved: the hitch force that moves the
c.g. is (I_body/180²)·a_h, and the seed's coupled runs changed the predictions by
less than 1 % (Appendix D). linveh models a_h = κ·a_truck, with a_truck the
truck's body acceleration at the pintle (bounce − 88.7 in × pitch; 88.7 = b +
40 in behind the truck's c.g.) predicted by the truck model on the same surface
and speed, and κ (``transfer``) the fraction transmitted by the bending tow arm
and the hitch joint (0 = the seed's fixed hitch; κ > 1 = amplification by the
arm's flexibility). The truck runs on other lanes ahead of the trailer; linveh
takes the hitch motion as uncorrelated with the trailer's own tire input
(adjacent lanes correlate 0.35–0.8, Table A-5, but through different transfer
paths and a time lag of tens of seconds along the tow length at 3 mph is not
that: the tow length is short, a choice documented here), so the PSDs add:

    S_pitch = S_pitch,model + κ²·S_a_truck,hitch · (g/180)²     ((rad/s²)²/Hz).

Applies to: vehicles hinged at a fixed hitch (feature ``"hitch"``,
:attr:`linveh.vehicles.Vehicle.hitch`; the description's ``[features] hitch =
true``) with a ``pitch`` channel. The effect is seed-specific by nature: the
towing vehicle is the seed's truck (its linear model, pintle 40 in behind its
rear axle); the arm is the vehicle's ``hitch_arm`` parameter where it has one
(the seed's trailer: 180 in), else 180 in.

Source: seed Appendix C (tow-arm bending, hitch motion), Appendix D (coupling
check, fixed hitch), Figure 5 (universal-joint hitch). Revealed by: trailer
pitch in ride/psd/rms data (pitch in excess of bounce/180 in); not by the
trailer's lab shake tests (the hitch is held fixed there).
"""

import hashlib

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register
from dataclasses import replace
from linveh.frequency import predict_psd
from linveh.workbench.model import VehicleModel, _surface_C

#: Distance of the truck's pintle behind its rear axle (in), as symbolic/coupled.py (choice).
HITCH_BEHIND_REAR_AXLE_IN = 40.0
#: Trailer hitch arm, c.g. to hitch (in), seed Table E-2 listing.
TRAILER_ARM_IN = 180.0

_CACHE: dict = {}


def truck_hitch_acc_psd(surface, speed_mph, f_hz):
    """PSD of the truck's vertical body acceleration at the pintle ((in/s²)²/Hz).

    The truck is the seed's linear model (with the surface's soil linearized as in
    :class:`linveh.workbench.VehicleModel`), on the same surface and speed.
    """
    f = np.asarray(f_hz, float)
    C = _surface_C(surface)
    soil = surface.get("soil") if isinstance(surface, dict) else getattr(surface, "soil", None)
    key = (C, float(speed_mph), repr(soil), hashlib.sha1(f.tobytes()).hexdigest())
    if key in _CACHE:
        return _CACHE[key]
    tm = VehicleModel("truck")
    s, filt, coh = tm._linear_parts(surface)
    b = float(s.params.value("b")) if "b" in s.params else 48.7
    row = np.zeros(s.n)
    row[s.dofs.index("z_b")] = 1.0
    row[s.dofs.index("theta_b")] = -(b + HITCH_BEHIND_REAR_AXLE_IN)     # nose-up pitch lowers the rear
    s = replace(s, outputs={**s.outputs, "_hitch": (row, "in/s^2", 1.0)})
    r = predict_psd(C, speed_mph, structure=s, f_hz=f, coherence=coh, input_filter=filt)
    out = np.asarray(r.psd["_hitch"], float)
    if len(_CACHE) > 256:
        _CACHE.clear()
    _CACHE[key] = out
    return out


def hitch_arm_in(model):
    """The hitch arm (in, c.g. to hitch) of ``model``'s vehicle: its ``hitch_arm`` parameter, else 180 in."""
    ps = model.base_params() if hasattr(model, "base_params") else None
    if ps is not None and "hitch_arm" in ps:
        return float(ps.value("hitch_arm"))
    return TRAILER_ARM_IN


@register
class HitchCoupling(Effect):
    """Hitch vertical motion κ × (truck rear motion) added to the trailer's measured pitch."""

    name = "hitch_coupling"
    reveals = ("psd", "ride", "rms")
    requires = ("hitch",)
    requires_channels = ("pitch",)
    summary = "truck rear motion transmitted through the tow arm moves the hitch (pitch channel)"

    def params(self):
        return ParameterSet([Parameter("transfer", 0.5, "", "choice: start of fit", min=0.0, max=4.0, vary=True,
                                       description="hitch acceleration / truck acceleration at the pintle")],
                            name=self.name)

    def neutral(self):
        return {"transfer": 0.0}

    def extra_psd(self, model, p, surface, speed_mph, f_hz, psd):
        k = p["transfer"]
        if k == 0 or "pitch" not in psd:
            return psd
        add = k * k * truck_hitch_acc_psd(surface, speed_mph, f_hz) / hitch_arm_in(model) ** 2
        out = dict(psd)
        out["pitch"] = psd["pitch"] + add
        return out
