"""ISO 8608 road classes and the conversion between C and Gd(n₀).

ISO 8608 writes the one-sided displacement PSD of a road as
``Gd(n) = Gd(n₀)·(n/n₀)^(−w)`` with n in cycles/m, n₀ = 0.1 cycles/m, Gd in
m³ (= m²/(cycle/m)), and w = 2 for the classes. The seed writes
``P(Ω) = C·Ω^(−2)`` with Ω in cycles/ft, P in ft²/(cycle/ft) and C in ft. With
w = 2 both are the same spectrum when

    C_m = Gd(n₀)·n₀²,   C_m = 0.3048·C_ft,

so ``Gd(n₀) = 0.3048·C_ft / n₀² = 30.48·C_ft`` m³ (C_ft in ft). Example: the
seed's soft surface, C = 0.000232 ft, is Gd(n₀) = 7.07×10⁻³ m³ (class E); the
centre 300 ft of the hard surface, C = 0.000014 ft, is 4.3×10⁻⁴ m³ (class C).

Classes (ISO 8608 Table, Gd(n₀) in 10⁻⁶ m³, geometric mean and limits):
A 16 (< 32), B 64 (32-128), C 256 (128-512), D 1024 (512-2048),
E 4096 (2048-8192), F 16384 (8192-32768), G 65536 (32768-131072), H 262144 (> 131072).
"""

from __future__ import annotations

import math

from linveh._validate import positive
from .profile import Profile
from .detrend import LAMBDA_SEED_FT
from .roughness import roughness

__all__ = ["N0_CYC_M", "CLASSES", "C_to_Gd", "Gd_to_C", "iso8608_class"]

#: Reference spatial frequency n₀, cycles/m.
N0_CYC_M = 0.1
FT_M = 0.3048
#: class -> (lower, geometric mean, upper) of Gd(n₀) in m³.
CLASSES = {c: (lo * 1e-6 if lo else 0.0, gm * 1e-6, hi * 1e-6 if hi else math.inf)
           for c, lo, gm, hi in [("A", 0, 16, 32), ("B", 32, 64, 128), ("C", 128, 256, 512),
                                 ("D", 512, 1024, 2048), ("E", 2048, 4096, 8192),
                                 ("F", 8192, 16384, 32768), ("G", 32768, 65536, 131072),
                                 ("H", 131072, 262144, None)]}


def C_to_Gd(C_ft):
    """ISO 8608 ``Gd(n₀)`` in m³ (n₀ = 0.1 cycle/m, w = 2) of a CΩ⁻² road: ``0.3048·C_ft/n₀²``.

    Parameters
    ----------
    C_ft : float
        Roughness coefficient, ft.
    """
    return FT_M * positive(C_ft, "C_ft", "ft") / N0_CYC_M ** 2


def Gd_to_C(Gd_n0_m3):
    """Roughness coefficient C in ft of an ISO 8608 road with ``Gd(n₀)`` in m³: ``Gd·n₀²/0.3048``."""
    return positive(Gd_n0_m3, "Gd_n0_m3", "m^3") * N0_CYC_M ** 2 / FT_M


def iso8608_class(x, lam_ft=None, trim_ft=0.0):
    """ISO 8608 road class (``"A"``..``"H"``) of a C value or of a profile.

    Parameters
    ----------
    x : float or Profile
        C in ft, or a raw profile whose C is estimated with
        :func:`linveh.terrain.roughness` (detrended with ``lam_ft``, ``trim_ft``
        dropped from each end).
    lam_ft : float or None
        Filter constant for a profile, ft (None: the seed's 16.4040 ft).
    trim_ft : float
        Length dropped from each end of a profile, ft.

    Returns
    -------
    str
        The class whose Gd(n₀) range contains ``C_to_Gd(C)`` (lower limit inclusive).
    """
    if isinstance(x, Profile):
        C = roughness(x, LAMBDA_SEED_FT if lam_ft is None else lam_ft, trim_ft).C_ft
    else:
        C = x
    g = C_to_Gd(C)
    for c, (lo, _, hi) in CLASSES.items():
        if lo <= g < hi:
            return c
    raise AssertionError("unreachable")
