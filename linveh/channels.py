"""Shared tables of measurement channels: units, CSV column names, shake-gain units.

At the bottom of the layers (ARCHITECTURE.md): the vehicle registry, the shake results and the
measurement-set format read them; :mod:`linveh.io.manifest`, :mod:`linveh.vehicles.registry` and
:mod:`linveh.shake.result` re-export them under their former names. Any vehicle's own channels
and units come from :func:`linveh.vehicles.get_vehicle` (``Vehicle.channel_units``,
``Vehicle.channel_column``); these tables name the seed's four channels.
"""

__all__ = ["COLUMN_SUFFIX", "CHANNEL_UNITS", "CHANNEL_COLUMN", "SEED_CHANNELS", "GAIN_UNITS"]

#: CSV column suffix of each acceleration unit.
COLUMN_SUFFIX = {"g": "g", "rad/s^2": "rad_s2", "in/s^2": "in_s2"}
#: The seed channels' units (any vehicle: ``Vehicle.channel_units``).
CHANNEL_UNITS = {"bounce": "g", "pitch": "rad/s^2", "roll": "rad/s^2", "wheel": "g"}
#: The seed channels' CSV columns of ride and psd files (any vehicle: ``Vehicle.channel_column``).
CHANNEL_COLUMN = {"bounce": "bounce_g", "pitch": "pitch_rad_s2", "roll": "roll_rad_s2", "wheel": "wheel_g"}
#: The seed's channels, in the order results list them.
SEED_CHANNELS = ("bounce", "pitch", "roll", "wheel")
#: Shake-gain unit of each seed channel (output per input g; ``linveh.shake.result.CHANNEL_UNITS``).
GAIN_UNITS = {"bounce": "g/g", "wheel": "g/g", "pitch": "(rad/s²)/g", "roll": "(rad/s²)/g"}
