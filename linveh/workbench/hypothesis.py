"""Hypotheses of the workbench: the :class:`Effect` protocol and the catalog (registry).

An :class:`Effect` is one named physical augmentation of the seed's linear model
(suspension friction, tire envelopment, ...), with bounded named parameters, a
docstring giving its physics and source, and the kinds of data that can reveal
it (``reveals``: ``"psd"``, ``"ride"``, ``"rms"``, ``"shake"``). It acts through
*hooks*, each an identity by default, so that a subclass overrides only what its
physics touches:

===========================  ===================================================
hook                         meaning
===========================  ===================================================
``modify_params``            a change of the base model's parameters (a wrong stiffness, damping,
                             mass: the parameter hypotheses of :mod:`linveh.workbench.parameters`)
``modify_structure``         a linear change of the :class:`~linveh.models.VehicleStructure`
``input_gain``               gain F(Ω) on every tire's elevation (Ω in cycles/ft)
``coherence``                left/right coherency γ (truck); ``None`` = no opinion
``soil``                     the linearized soil under the tires of a surface
``equivalent_linear``        amplitude-dependent suspension stiffness/damping increments
``extra_psd``                an additional input path added to the output PSDs
``process_psd``              the measurement chain's processing of a PSD (psd files only: an analyser)
``channel_response``         the measurement chain of one output channel: amplitude response |H(f)|
                             of its sensor / filter / calibration; acts on every prediction of that
                             channel (PSD × |H|², RMS of that PSD, shake gain × |H|), never on the road
``nonlinear_options``        keyword arguments for ``linveh.nonlinear.core.run`` / shake simulation
===========================  ===================================================

The composed model that runs the hooks is :class:`linveh.workbench.model.VehicleModel`.
"""

from __future__ import annotations

import importlib
import math

import numpy as np

from linveh.params import ParameterSet

__all__ = ["Effect", "catalog", "get", "register", "SEED_BAND_HZ", "INTERNAL_PREFIX", "CHANNELS"]

#: The seed's analysis band, 2 to 200 rad/s (Appendix C), Hz.
SEED_BAND_HZ = (0.318, 31.8)
#: Prefix of internal (non-suspension) elements added to ``susp`` by the soil linearization.
INTERNAL_PREFIX = "tire_"
#: Seed output channels per vehicle.
CHANNELS = {"trailer": ("bounce", "pitch", "wheel"), "truck": ("bounce", "pitch", "roll")}
#: Modules of the built-in catalog under :mod:`linveh.workbench.effects` (one effect each).
BUILTIN_EFFECTS = ("suspension_friction", "tire_envelopment", "lane_coherence", "input_scale",
                   "bump_stop", "soil_compliance", "hitch_coupling", "constant_q_processing",
                   "sensor_lowpass", "channel_gain")

_REGISTRY: dict = {}


# ----------------------------------------------------------------------------- registry
def register(cls):
    """Class decorator: add an :class:`Effect` subclass to the catalog under ``cls.name``."""
    if not (isinstance(cls, type) and issubclass(cls, Effect)):
        raise ValueError(f"register: expected an Effect subclass, got {cls!r}")
    if not cls.name or not isinstance(cls.name, str):
        raise ValueError(f"register: {cls.__name__} needs a non-empty string class attribute 'name'")
    _REGISTRY[cls.name] = cls
    return cls


def _load_catalog():
    for mod in BUILTIN_EFFECTS:
        importlib.import_module(f"linveh.workbench.effects.{mod}")


def catalog() -> dict:
    """All known effects: ``name -> Effect subclass`` (the built-in catalog plus registered user effects)."""
    _load_catalog()
    return dict(_REGISTRY)


def get(name):
    """The effect class called ``name`` (``ValueError`` naming the known ones otherwise)."""
    cat = catalog()
    if name not in cat:
        raise ValueError(f"effect: unknown effect {name!r}; known: {', '.join(sorted(cat))}")
    return cat[name]


# ----------------------------------------------------------------------------- Effect
class Effect:
    """Base class of a physical effect (see the module docstring for the hooks).

    Subclass attributes
    -------------------
    name : str
        Registry name, e.g. ``"suspension_friction"``.
    reveals : tuple of str
        Data kinds that can reveal the effect: ``"psd"``, ``"ride"``, ``"rms"``, ``"shake"``.
    vehicles : tuple of str
        Vehicles the effect applies to.
    log_params : tuple of str
        Parameters fitted on a logarithmic scale (positive, wide ranges).

    A subclass defines :meth:`params` (its bounded parameters; their default
    values are the fit's starting point) and :meth:`neutral` (values at which the
    effect changes nothing, or ``None`` where that is only a limit), and overrides
    the hooks its physics needs. Hooks receive ``p``, a plain ``{name: value}``
    dict of the effect's parameter values.
    """

    name: str = ""
    reveals: tuple = ()
    vehicles: tuple = ("trailer", "truck")
    log_params: tuple = ()
    #: One line on what the effect is, for tables.
    summary: str = ""
    #: Start-grid points of a one-parameter fit (the diagnosis): 16 guards against local minima (the
    #: envelopment's sinc has zeros); 7 suffice for a response monotone or unimodal in the parameter.
    fit_grid: int = 16

    # parameters ---------------------------------------------------------------
    def params(self) -> ParameterSet:
        """Bounded parameters (``vary=True``); their values are the default starting point."""
        raise NotImplementedError(f"{type(self).__name__}.params() is not defined")

    def neutral(self):
        """Parameter values at which the effect is the identity (dict), or ``None`` if only a limit."""
        return None

    def check_values(self, values) -> dict:
        """Validate ``values`` against :meth:`params` and fill defaults.

        Parameters
        ----------
        values : dict
            ``{param name: value}`` in the parameters' units; missing names take
            their default values.

        Returns
        -------
        dict
            Complete ``{name: float}``.
        """
        ps = self.params()
        out = ps.values()
        for k, v in dict(values or {}).items():
            if k not in ps:
                raise ValueError(f"{self.name}: unknown parameter {k!r}; known: {', '.join(ps)}")
            try:
                x = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"{self.name}.{k}: expected a number, got {v!r}") from None
            p = ps[k]
            if not math.isfinite(x) or not (p.min <= x <= p.max):
                raise ValueError(f"{self.name}.{k}: value {v!r} outside its bounds [{p.min}, {p.max}] {p.unit}")
            out[k] = x
        return out

    def applies(self, vehicle, kinds=None) -> bool:
        """Whether the effect can act on ``vehicle`` and be seen in data of ``kinds`` (iterable)."""
        if vehicle not in self.vehicles:
            return False
        return kinds is None or bool(set(kinds) & set(self.reveals))

    # hooks (identity defaults) ------------------------------------------------
    def modify_params(self, params, p):
        """Change of the base vehicle's :class:`~linveh.params.ParameterSet` (default: unchanged).

        Applied before :func:`linveh.models.structure` builds the structure, so that every
        derived quantity (static loads, the soil's linearization, the nonlinear simulator's
        matrices) follows the changed parameter. Returns a ParameterSet.
        """
        return params

    def modify_structure(self, struct, p):
        """Linear change of the structure (default: unchanged). Returns a VehicleStructure."""
        return struct

    def input_gain(self, struct, p, omega_cyc_ft):
        """Gain multiplying each tire's elevation input at wavenumbers Ω (cycles/ft); default ``None`` (= 1)."""
        return None

    def coherence(self, struct, p):
        """Left/right coherency γ (number or callable of Ω, cycles/ft), or ``None`` (no opinion)."""
        return None

    def soil(self, soil, p, vehicle):
        """Linearized soil under the tires (dict ``k_lb_in``, ``c_lb_s_in``, ``m_e_lb_s2_in``) or ``None`` (rigid).

        ``soil`` is the surface's own soil (same form) or ``None``; default: unchanged.
        """
        return soil

    def equivalent_linear(self, struct, p, response_level):
        """Equivalent linear increments of the suspension elements at a response level.

        Parameters
        ----------
        struct : VehicleStructure
            Current linear structure (suspension elements named ``struct.susp``;
            names starting with ``INTERNAL_PREFIX`` are not suspension elements).
        p : dict
            Effect parameter values.
        response_level : dict
            ``"kind"``: ``"random"`` or ``"sine"``; ``"susp_rms_in"`` and
            ``"susp_rate_rms_in_s"`` (random, shape (..., ns)) or ``"susp_amp_in"``,
            ``"susp_rate_amp_in_s"`` and ``"omega_rad_s"`` (sine, shape (..., ns)).

        Returns
        -------
        None or (dk, dc)
            Stiffness (lb/in) and damping (lb·s/in) increments, arrays broadcastable
            to the level arrays; ``None`` = no amplitude-dependent element.
        """
        return None

    def extra_psd(self, model, p, surface, speed_mph, f_hz, psd):
        """Add PSDs of further input paths to ``psd`` (dict channel -> array); default unchanged."""
        return psd

    def process_psd(self, f_hz, psd, p, f_out=None):
        """Measurement-chain processing of one PSD array (f in Hz); default unchanged.

        ``VehicleModel`` passes the PSD on a fine log grid ``f_hz`` reaching beyond the
        requested frequencies and asks for the result at ``f_out`` (Hz; ``None`` = on
        ``f_hz``). A user's hook with only ``(f_hz, psd, p)`` is interpolated.
        """
        if f_out is None:
            return psd
        return np.exp(np.interp(np.log(f_out), np.log(f_hz), np.log(np.maximum(psd, 1e-300))))

    def channel_response(self, struct, p, channel, f_hz):
        """Amplitude response of the measurement chain of one output channel; default ``None`` (= 1).

        Parameters
        ----------
        struct : VehicleStructure
        p : dict
            Effect parameter values.
        channel : str
            Output channel (``"bounce"``, ``"pitch"``, ``"wheel"`` | ``"roll"``).
        f_hz : ndarray
            Frequencies (Hz), > 0.

        Returns
        -------
        None or ndarray
            |H(f)| (real ≥ 0; a complex response is reduced to its modulus), broadcastable to
            ``f_hz``; ``None`` leaves the channel unchanged. The composed model multiplies the
            channel's PSD by |H|² (every run kind: the sensor is in every record), its shake gains
            by |H(f_row)| and integrates its RMS from that PSD.
        """
        return None

    def nonlinear_options(self, struct, p) -> dict:
        """Keyword arguments for ``linveh.nonlinear.core.run`` / ``linveh.shake.shake_test``."""
        return {}

    def __repr__(self):
        return f"<effect {self.name}>"


