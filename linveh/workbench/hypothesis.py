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
``coherence``                coherency γ between the tracks (vehicles with two or more); ``None`` = no opinion
``soil``                     the linearized soil under the tires of a surface
``equivalent_linear``        amplitude-dependent suspension stiffness/damping increments
``extra_psd``                an additional input path added to the output PSDs
``process_psd``              the measurement chain's processing of a PSD (psd files only: an analyser)
``channel_response``         the measurement chain of one output channel: amplitude response |H(f)|
                             of its sensor / filter / calibration; acts on every prediction of that
                             channel (PSD × |H|², RMS of that PSD, shake gain × |H|), never on the road
``nonlinear_options``        keyword arguments for ``linveh.nonlinear.core.run`` / shake simulation
===========================  ===================================================

Which vehicles an effect applies to is decided by the vehicle's *features*, never by its name:
an effect declares what it needs (``requires``: names of :data:`FEATURES`, e.g. ``"two_tracks"``
for a left/right coherency, ``"hitch"`` for the trailer's hitch coupling; ``requires_channels``:
output channels it acts on) and :meth:`Effect.applies_to` asks the
:class:`~linveh.vehicles.Vehicle` (:func:`linveh.vehicles.get_vehicle`). Effects that come in one
variant per channel (``channel_gain:<channel>``) are a *family* (:func:`register_family`): the
variants of a vehicle's channels are made when :func:`catalog` is asked for that vehicle (or
:func:`get` for that name). ``Effect.vehicles`` remains as a compatibility view: the seed's two
vehicles (``"trailer"``, ``"truck"``) the effect applies to (a user's effect may still set it to
a tuple of vehicle names, which then restricts it to those names).

The composed model that runs the hooks is :class:`linveh.workbench.model.VehicleModel`.
"""

from __future__ import annotations

import importlib
import math

import numpy as np

from linveh.params import ParameterSet
from linveh.vehicles import get_vehicle

__all__ = ["Effect", "catalog", "get", "register", "register_family", "SEED_BAND_HZ", "INTERNAL_PREFIX",
           "CHANNELS", "FEATURES", "SEED_VEHICLES", "vehicle_of"]

#: The seed's analysis band, 2 to 200 rad/s (Appendix C), Hz.
SEED_BAND_HZ = (0.318, 31.8)
#: Prefix of internal (non-suspension) elements added to ``susp`` by the soil linearization.
INTERNAL_PREFIX = "tire_"
#: Seed output channels per vehicle (compatibility table for the seed's two vehicles; every other
#: vehicle's channels are ``linveh.vehicles.get_vehicle(v).channels``).
CHANNELS = {"trailer": ("bounce", "pitch", "wheel"), "truck": ("bounce", "pitch", "roll")}
#: The seed's two vehicles: what the compatibility view ``Effect.vehicles`` lists.
SEED_VEHICLES = ("trailer", "truck")
#: Vehicle features an effect may require (``Effect.requires``): name -> (test on a
#: :class:`~linveh.vehicles.Vehicle`, what it means).
FEATURES = {
    "two_tracks": (lambda v: v.n_tracks >= 2, "two or more tracks (a left/right input pair)"),
    "hitch": (lambda v: bool(v.hitch), "a fixed hitch (the description's [features] hitch = true)"),
    "soil_tire": (lambda v: v.soil_tire is not None,
                  "the tire data of the seed-soil derivation (the description's [soil] table)"),
}
#: Modules of the built-in catalog under :mod:`linveh.workbench.effects` (one effect each).
BUILTIN_EFFECTS = ("suspension_friction", "tire_envelopment", "lane_coherence", "input_scale",
                   "bump_stop", "soil_compliance", "hitch_coupling", "constant_q_processing",
                   "sensor_lowpass", "channel_gain")

_REGISTRY: dict = {}
#: Families of effects with one variant per vehicle item: prefix -> (factory(suffix) -> class or None,
#: members(vehicle) -> iterable of suffixes).
_FAMILIES: dict = {}


def vehicle_of(vehicle):
    """The :class:`~linveh.vehicles.Vehicle` of ``vehicle`` (anything :func:`linveh.vehicles.get_vehicle` takes)."""
    return get_vehicle(vehicle)


# ----------------------------------------------------------------------------- registry
def register(cls):
    """Class decorator: add an :class:`Effect` subclass to the catalog under ``cls.name``."""
    if not (isinstance(cls, type) and issubclass(cls, Effect)):
        raise ValueError(f"register: expected an Effect subclass, got {cls!r}")
    if not cls.name or not isinstance(cls.name, str):
        raise ValueError(f"register: {cls.__name__} needs a non-empty string class attribute 'name'")
    _REGISTRY[cls.name] = cls
    return cls


def register_family(prefix, factory, members):
    """Register a family of effects named ``<prefix><suffix>`` (e.g. ``channel_gain:`` + a channel).

    Parameters
    ----------
    prefix : str
        Name prefix, ending in ``":"``.
    factory : callable
        ``factory(suffix)`` -> the registered Effect subclass of that member (or None when the
        suffix names no member).
    members : callable
        ``members(vehicle)`` -> the suffixes a :class:`~linveh.vehicles.Vehicle` has (its channels).
    """
    if not (isinstance(prefix, str) and prefix.endswith(":") and len(prefix) > 1):
        raise ValueError(f"register_family: prefix must be a name ending in ':', got {prefix!r}")
    _FAMILIES[prefix] = (factory, members)


def _load_catalog():
    for mod in BUILTIN_EFFECTS:
        importlib.import_module(f"linveh.workbench.effects.{mod}")


def catalog(vehicle=None) -> dict:
    """All known effects: ``name -> Effect subclass`` (the built-in catalog plus registered user effects).

    Parameters
    ----------
    vehicle : optional
        A vehicle (anything :func:`linveh.vehicles.get_vehicle` takes): the family members of its
        items are added first (``channel_gain:seat`` for a vehicle with a ``seat`` channel). The
        catalog is not filtered: ask :meth:`Effect.applies_to` which effects apply.
    """
    _load_catalog()
    if vehicle is not None:
        v = vehicle_of(vehicle)
        for prefix, (factory, members) in _FAMILIES.items():
            for suffix in members(v):
                if prefix + suffix not in _REGISTRY:
                    factory(suffix)
    return dict(_REGISTRY)


def get(name):
    """The effect class called ``name`` (``ValueError`` naming the known ones otherwise).

    A family member (``channel_gain:<channel>``) is made on first use.
    """
    cat = catalog()
    if name not in cat and isinstance(name, str):
        for prefix, (factory, _) in _FAMILIES.items():
            suffix = name[len(prefix):]
            if name.startswith(prefix) and suffix.isidentifier():
                cls = factory(suffix)
                if cls is not None:
                    return cls
    if name not in cat:
        raise ValueError(f"effect: unknown effect {name!r}; known: {', '.join(sorted(cat))}")
    return cat[name]


class _SeedVehicles:
    """``Effect.vehicles``: the seed's vehicles (:data:`SEED_VEHICLES`) the effect applies to.

    A compatibility view for code written before vehicles were descriptions; applicability is
    :meth:`Effect.applies_to` (by features). A subclass or an instance may set ``vehicles`` to a
    tuple of vehicle names, which then restricts the effect to those names.
    """

    def __get__(self, obj, cls):
        if obj is None:
            return tuple(v for v in SEED_VEHICLES if _applies(cls, v))
        return tuple(v for v in SEED_VEHICLES if obj.applies_to(v))


def _declared_vehicles(h):
    """The names a user's effect restricts itself to (``vehicles = (...)``), or None."""
    inst = getattr(h, "__dict__", {}) if not isinstance(h, type) else {}
    if "vehicles" in inst:
        return tuple(inst["vehicles"])
    for klass in (h if isinstance(h, type) else type(h)).__mro__:
        if "vehicles" in klass.__dict__:
            val = klass.__dict__["vehicles"]
            return None if isinstance(val, _SeedVehicles) else tuple(val)
    return None


def _applies(h, vehicle):
    """Whether effect (class or instance) ``h`` applies to ``vehicle`` (features, channels, declared names)."""
    v = vehicle_of(vehicle)
    names = _declared_vehicles(h)
    if names is not None and v.name not in names:
        return False
    for feat in getattr(h, "requires", ()):
        if feat not in FEATURES:
            raise ValueError(f"effect {getattr(h, 'name', h)!r}: requires unknown feature {feat!r}; "
                             f"known: {', '.join(FEATURES)}")
        if not FEATURES[feat][0](v):
            return False
    return all(c in v.channels for c in getattr(h, "requires_channels", ()))


# ----------------------------------------------------------------------------- Effect
class Effect:
    """Base class of a physical effect (see the module docstring for the hooks).

    Subclass attributes
    -------------------
    name : str
        Registry name, e.g. ``"suspension_friction"``.
    reveals : tuple of str
        Data kinds that can reveal the effect: ``"psd"``, ``"ride"``, ``"rms"``, ``"shake"``.
    requires : tuple of str
        Vehicle features the effect needs (names of :data:`FEATURES`; default none: every vehicle).
    requires_channels : tuple of str
        Output channels the effect acts on (the vehicle must have them; default none).
    vehicles : tuple of str
        Compatibility view (read-only unless a user's effect sets it): the seed vehicles the effect
        applies to; see :meth:`applies_to`.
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
    requires: tuple = ()
    requires_channels: tuple = ()
    vehicles = _SeedVehicles()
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

    def applies_to(self, vehicle) -> bool:
        """Whether the effect can act on ``vehicle`` (a name, description path, Vehicle, ...).

        Decided by the vehicle's features (:attr:`requires`, :attr:`requires_channels`), and by the
        names of ``vehicles`` where a user's effect sets it.
        """
        return _applies(self, vehicle)

    def applies(self, vehicle, kinds=None) -> bool:
        """Whether the effect can act on ``vehicle`` and be seen in data of ``kinds`` (iterable)."""
        if not self.applies_to(vehicle):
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
            Output channel (one of the vehicle's channels, e.g. ``"bounce"``, ``"pitch"``).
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


