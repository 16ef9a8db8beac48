"""The stated physical ranges of linveh's file formats (:data:`LIMITS`), one table for every reader.

At the bottom of the layers (ARCHITECTURE.md): the measurement-set format (:mod:`linveh.io.manifest`,
which re-exports :data:`LIMITS`), the profile CSV (:mod:`linveh.terrain.profile`) and the shake CSV
(:mod:`linveh.shake.result`) check their numbers against it. The reasons of each range are in the
table and in :mod:`linveh.io.manifest`'s docstring.
"""

from linveh._validate import C_FT_LIMITS, FREQ_HZ_LIMITS, SPEED_MPH_LIMITS
from linveh.csvread import Limit
from linveh.units import G_IN_S2

__all__ = ["LIMITS"]

#: Stated physical ranges of the format (see the module docstring for the reasons).
LIMITS = {
    "speed_mph": Limit(*SPEED_MPH_LIMITS, "mph", "the public API's speed range"),
    "roughness_C_ft": Limit(*C_FT_LIMITS, "ft", "the public API's range of C; ISO 8608 class H tops at ~0.017 ft"),
    "acceleration_g": Limit(-100.0, 100.0, "g", "beyond what a road vehicle's ride accelerometer records"),
    "acceleration_rad/s^2": Limit(-1e4, 1e4, "rad/s^2", "100 g at 3.9 in from the axis"),
    "acceleration_in/s^2": Limit(-100.0 * G_IN_S2, 100.0 * G_IN_S2, "in/s^2",
                                 "100 g: beyond what a road vehicle's ride accelerometer records"),
    "rms_g": Limit(1e-9, 100.0, "g", "from below any accelerometer's noise floor to beyond a road vehicle's "
                                     "ride accelerometer"),
    "rms_rad/s^2": Limit(1e-9, 1e4, "rad/s^2", "from below any sensor's noise floor to 100 g at 3.9 in from "
                                             "the axis"),
    "rms_in/s^2": Limit(1e-9, 100.0 * G_IN_S2, "in/s^2", "from below any accelerometer's noise floor to 100 g"),
    "t_s": Limit(-1e10, 1e10, "s", "covers Unix time stamps"),
    "sample_rate_hz": Limit(1.0, 2e4, "Hz", "below 1 Hz no band of the ride analysis is sampled; above 20 kHz "
                                            "the Nyquist frequency leaves the public API's frequency range"),
    "f_hz": Limit(0.0, FREQ_HZ_LIMITS[1], "Hz", "the public API's frequency range"),
    "psd": Limit(0.0, 1e8, "unit^2/Hz", "a 100 g sine in a 1e-4 Hz bin is 5e7 g^2/Hz"),
    "x_ft": Limit(-1e7, 1e7, "ft", "1,900 miles of road"),
    "height_ft": Limit(-3e4, 3e4, "ft", "elevations on Earth (Everest is 29,032 ft)"),
    "spacing_ft": Limit(1e-3, 100.0, "ft", "profilometers sample every 0.01 to 1 ft, the seed every 5 and 15 in"),
    "crg_offset_m": Limit(-100.0, 100.0, "m", "wider than any road"),
    "k_lb_in": Limit(1.0, 1e7, "lb/in", "the seed's soils are 715 and 995 lb/in; 1e7 lb/in is rigid for a tire"),
    "c_lb_s_in": Limit(0.0, 1e5, "lb*s/in", "the seed's soils are 29 and 37 lb*s/in"),
    "m_e_lb_s2_in": Limit(1e-6, 100.0, "lb*s^2/in", "the seed's soils are 0.007 and 0.010 lb*s^2/in; "
                                                    "100 lb*s^2/in is 38,600 lb"),
    "shake_freq_hz": Limit(*FREQ_HZ_LIMITS, "Hz", "the public API's frequency range"),
    "input_disp_pp_in": Limit(1e-9, 100.0, "in", "from 0.025 nm to a shaker's stroke"),
    "gain": Limit(1e-9, 1e4, "per g", "output over input acceleration, from below any noise floor"),
    "phase_deg": Limit(-3600.0, 3600.0, "deg", "ten turns of unwrapped phase"),
}
