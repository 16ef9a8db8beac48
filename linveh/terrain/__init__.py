"""Terrain: profiles, the seed's traces, detrending, roughness C, spectra, random profiles, ISO 8608.

* :class:`Profile`, :func:`seed_profile`, :func:`seed_profiles` (NASA CR-1399 Tables A-7..A-13);
* :func:`detrend` -- the seed's zero-phase exponential filter (λ = 5 m = 16.4040 ft);
* :func:`roughness` -- RMS, AA, RMS/AA and C (Equations A-1, A-2, 2);
* :func:`psd`, :func:`apd`, :func:`cross_spectrum`;
* :func:`random_profile` -- P(Ω) = CΩ⁻² tracks, optionally two with a coherence;
* :class:`ProfileSpectrum` -- the input spectrum of a measured trace (or pair) as the
  vehicle sees it (linear interpolation), for predictions on actual profiles;
* :func:`iso8608_class`, :func:`C_to_Gd`, :func:`Gd_to_C`, :func:`iso8608_fit` (Gd(n₀), w, class and
  intervals of a measured profile);
* :func:`iri` -- International Roughness Index (ASTM E1926), m/km and in/mi;
* :func:`read_crg`, :func:`write_crg`, :class:`RoadSurface`, :func:`belgian_block` -- ASAM
  OpenCRG road surfaces (metres) and their tracks as profiles.

Units: positions, heights and C in ft; spatial frequency in cycles/ft; PSD in ft²/(cycle/ft).
"""

import importlib
import sys
import types

# start-up: the names are imported from their submodules on first use (PEP 562), so that a prediction
# that needs one module (e.g. input_spectrum) does not import them all (iri.py imports scipy.signal, 1 s)
_NAMES = {
    "profile": ("Profile", "seed_profile", "seed_profiles", "SEED_LANES", "MIN_POINTS", "periodic_extension"),
    "detrend": ("detrend", "detrend_heights", "highpass_gain", "LAMBDA_SEED_FT", "variance_from_C",
                "C_from_variance"),
    "roughness": ("Roughness", "roughness"),
    "spectra": ("psd", "apd", "cross_spectrum", "CrossSpectrum"),
    "random": ("random_profile",),
    "iso8608": ("iso8608_class", "C_to_Gd", "Gd_to_C", "CLASSES", "iso8608_fit", "Iso8608Fit"),
    "seed_cross": ("seed_cross_spectra",),
    "input_spectrum": ("ProfileSpectrum", "profile_spectrum"),
    "iri": ("iri", "Iri"),
    "crg": ("CrgError", "RoadSurface", "read_crg", "write_crg", "belgian_block"),
}
#: public name -> (submodule, its name there)
_LAZY = {("ISO8608_CLASSES" if n == "CLASSES" else n): (m, n) for m, names in _NAMES.items() for n in names}


def __getattr__(name):
    try:
        mod, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'linveh.terrain' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"{__name__}.{mod}"), attr)
    globals()[name] = value
    return value


class _Package(types.ModuleType):
    """``linveh.terrain`` whose ``iri``, ``detrend``, ``roughness`` stay the functions (as when imported eagerly).

    The import system binds a submodule to its name in the package when it is first loaded
    (``import linveh.terrain.iri``); these three names are functions of their submodules.
    """

    def __setattr__(self, name, value):
        if name in _SHADOWED and isinstance(value, types.ModuleType):
            value = getattr(value, name)
        super().__setattr__(name, value)


_SHADOWED = {m for m, names in _NAMES.items() if m in names}
sys.modules[__name__].__class__ = _Package


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = ["Profile", "seed_profile", "seed_profiles", "SEED_LANES", "MIN_POINTS", "periodic_extension",
           "detrend", "detrend_heights", "highpass_gain", "LAMBDA_SEED_FT",
           "variance_from_C", "C_from_variance", "Roughness", "roughness",
           "psd", "apd", "cross_spectrum", "CrossSpectrum", "random_profile",
           "iso8608_class", "C_to_Gd", "Gd_to_C", "ISO8608_CLASSES", "iso8608_fit", "Iso8608Fit", "seed_cross_spectra",
           "ProfileSpectrum", "profile_spectrum", "iri", "Iri",
           "CrgError", "RoadSurface", "read_crg", "write_crg", "belgian_block"]
