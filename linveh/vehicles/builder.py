"""A Python builder of vehicle descriptions, with the same content as a description file.

Examples
--------
>>> from linveh.vehicles import VehicleBuilder
>>> b = VehicleBuilder("quarter_car", title="quarter car")
>>> _ = (b.parameter("m_body", 1.0, "lb*s^2/in", min=0, positive=True, identify=True)
...       .parameter("m_wheel", 0.1, "lb*s^2/in", min=0, positive=True)
...       .parameter("k_susp", 100.0, "lb/in", min=0).parameter("c_susp", 5.0, "lb*s/in", min=0)
...       .parameter("k_tire", 1000.0, "lb/in", min=0).parameter("c_tire", 0.5, "lb*s/in", min=0)
...       .coordinate("z_b", "in", mode="sprung").coordinate("z_w", "in", mode="unsprung")
...       .body("body", mass="m_body", z="z_b").body("wheel", mass="m_wheel", z="z_w")
...       .suspension("susp", k="k_susp", c="c_susp", wheel_side=("wheel", 0, 0), body_side=("body", 0, 0))
...       .track("center", y_in=0)
...       .tire("tire", body="wheel", track="center", k="k_tire", c="c_tire")
...       .output("bounce", "g", coordinate="z_b"))
>>> desc = b.build()
>>> desc.name, [c.name for c in desc.coordinates]
('quarter_car', ['z_b', 'z_w'])
"""

from __future__ import annotations

import copy

from .._validate import ArgumentError, fmt
from .description import VehicleDescription

__all__ = ["VehicleBuilder"]


def _attachment(a, what):
    """``("body", x, y)``, ``("body",)``, ``"body"`` or a dict -> the description's attachment table."""
    if isinstance(a, dict):
        return dict(a)
    if isinstance(a, str):
        return {"body": a}
    if isinstance(a, (tuple, list)) and 1 <= len(a) <= 3:
        d = {"body": a[0]}
        if len(a) > 1:
            d["x_in"] = a[1]
        if len(a) > 2:
            d["y_in"] = a[2]
        return d
    raise ArgumentError(f"{what}: expected a body name, (body, x_in, y_in) or a dict, got {fmt(a)}")


class VehicleBuilder:
    """Build a :class:`~linveh.vehicles.description.VehicleDescription` in Python.

    Each method adds one entry (the keys of the description file, as keyword arguments) and
    returns the builder, so calls chain. :meth:`build` validates with the same rules and
    named errors as a file (the place is ``VehicleBuilder('<name>'): tires[0] ('t').track``);
    :meth:`save` writes the description as TOML or JSON.

    Parameters
    ----------
    name : str
        The vehicle's name (letters, digits, _).
    title, notes : str, optional
    hitch : bool, optional
        ``[features] hitch``: hinged at a fixed hitch.
    """

    def __init__(self, name, title="", notes="", hitch=False):
        self._d = {"name": name}
        if title:
            self._d["title"] = title
        if notes:
            self._d["notes"] = notes
        if hitch:
            self._d["features"] = {"hitch": hitch}
        for k in ("parameters", "coordinates", "bodies", "suspensions", "tracks", "tires", "outputs"):
            self._d[k] = []

    def _add(self, section, entry):
        self._d[section].append({k: v for k, v in entry.items() if v is not None})
        return self

    def parameter(self, name, value, unit="", min=None, max=None, source="", description="", identify=False,
                  positive=False):
        """A parameter: ``value`` in ``unit`` (any unit of its kind, US or SI: ``"kg"``, ``"N/m"``,
        ``"lb*s^2/in"``; read as in a file), bounds, source; ``positive`` (> 0), ``identify`` (diagnosable)."""
        return self._add("parameters", dict(name=name, value=value, unit=unit or None, min=min, max=max,
                                            source=source or None, description=description or None,
                                            identify=identify or None, positive=positive or None))

    def coordinate(self, name, unit, mode=None, seed_hz=None):
        """A generalized coordinate (``unit`` "in" or "rad") with its optional mode name and seed frequency."""
        return self._add("coordinates", dict(name=name, unit=unit, mode=mode, seed_hz=seed_hz))

    def body(self, name, mass, z=None, pitch=None, roll=None, I_pitch=None, I_roll=None):
        """A rigid body: mass and inertias (parameter expressions), motion (coordinate expressions)."""
        return self._add("bodies", dict(name=name, mass=mass, z=z, pitch=pitch, roll=roll, I_pitch=I_pitch,
                                        I_roll=I_roll))

    def suspension(self, name, k, c=None, wheel_side=None, body_side=None):
        """A spring-damper between ``wheel_side`` and ``body_side`` (each ``(body, x_in, y_in)`` or a dict,
        such as ``{"body": "body", "x_m": 1.2}`` for a point in another unit)."""
        return self._add("suspensions", dict(
            name=name, k=k, c=c,
            wheel_side=None if wheel_side is None else _attachment(wheel_side, "wheel_side"),
            body_side=None if body_side is None else _attachment(body_side, "body_side")))

    def track(self, name, y_in=None, **lengths):
        """A road track (wheel path) at lateral position ``y_in`` (in, + left; default 0), or the same
        in another unit: ``y_m=0.8`` (``y_ft``, ``y_mm``, ``y_cm``, ``y_m``)."""
        return self._add("tracks", dict(name=name, y_in=y_in, **lengths))

    def tire(self, name, body, track, k, c=None, x_behind_front_in=None, x_in=None, y_in=None, shake_input=None,
             **lengths):
        """A tire under ``body`` on ``track``, ``x_behind_front_in`` behind the first axle; a position may
        be given in another unit instead (``x_behind_front_m=2.7``, ``x_mm``, ``y_m``, ...)."""
        return self._add("tires", dict(name=name, body=body, track=track, x_behind_front_in=x_behind_front_in,
                                       k=k, c=c, x_in=x_in, y_in=y_in, shake_input=shake_input, **lengths))

    def output(self, name, unit, coordinate=None, point=None, scale=None):
        """An acceleration output of a ``coordinate`` or at a body ``point`` (``(body, x_in, y_in)``)."""
        return self._add("outputs", dict(name=name, unit=unit, coordinate=coordinate,
                                         point=None if point is None else _attachment(point, "point"),
                                         scale=scale))

    def soil(self, diameter_in, deflection_in, width_in, contact_area_ft2, recovery_lb_in):
        """Tire data of the seed-soil derivation (the same for every tire)."""
        self._d["soil"] = dict(diameter_in=diameter_in, deflection_in=deflection_in, width_in=width_in,
                               contact_area_ft2=contact_area_ft2, recovery_lb_in=recovery_lb_in)
        return self

    def shake_inputs(self, *names):
        """Order of the shake-CSV inputs (default: the tires' ``shake_input`` names in tire order)."""
        self._d["shake_inputs"] = list(names)
        return self

    def to_dict(self) -> dict:
        """The description content so far (a copy; not validated)."""
        return copy.deepcopy(self._d)

    def build(self) -> VehicleDescription:
        """Validate and return the description (:class:`VehicleDescriptionError` on a mistake)."""
        return VehicleDescription.from_dict(self.to_dict(), source=f"VehicleBuilder({self._d['name']!r})")

    def save(self, path, overwrite=False):
        """Validate, then write the description to ``path`` (``.toml`` or ``.json``); returns the Path."""
        return self.build().save(path, overwrite=overwrite)
