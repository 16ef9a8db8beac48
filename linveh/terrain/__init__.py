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

from .profile import Profile, seed_profile, seed_profiles, SEED_LANES, MIN_POINTS, periodic_extension
from .detrend import (detrend, detrend_heights, highpass_gain, LAMBDA_SEED_FT,
                      variance_from_C, C_from_variance)
from .roughness import Roughness, roughness
from .spectra import psd, apd, cross_spectrum, CrossSpectrum
from .random import random_profile
from .iso8608 import iso8608_class, C_to_Gd, Gd_to_C, CLASSES as ISO8608_CLASSES, iso8608_fit, Iso8608Fit
from .seed_cross import seed_cross_spectra
from .input_spectrum import ProfileSpectrum, profile_spectrum
from .iri import iri, Iri
from .crg import CrgError, RoadSurface, read_crg, write_crg, belgian_block

__all__ = ["Profile", "seed_profile", "seed_profiles", "SEED_LANES", "MIN_POINTS", "periodic_extension",
           "detrend", "detrend_heights", "highpass_gain", "LAMBDA_SEED_FT",
           "variance_from_C", "C_from_variance", "Roughness", "roughness",
           "psd", "apd", "cross_spectrum", "CrossSpectrum", "random_profile",
           "iso8608_class", "C_to_Gd", "Gd_to_C", "ISO8608_CLASSES", "iso8608_fit", "Iso8608Fit", "seed_cross_spectra",
           "ProfileSpectrum", "profile_spectrum", "iri", "Iri",
           "CrgError", "RoadSurface", "read_crg", "write_crg", "belgian_block"]
