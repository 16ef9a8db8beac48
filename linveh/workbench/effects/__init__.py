"""The effect catalog: one module per physical effect, each one :class:`~linveh.workbench.hypothesis.Effect`
subclass registered under its ``name``.

Modules: ``suspension_friction``, ``tire_envelopment``, ``lane_coherence``, ``input_scale``,
``bump_stop``, ``soil_compliance``, ``hitch_coupling`` (vehicle physics); ``constant_q_processing``,
``sensor_lowpass``, ``channel_gain`` (the measurement chain: the last two act through the
``channel_response`` hook on one recorded channel, never on the road input).
No effect names a vehicle: each declares what it needs of one (``requires``: features such as
``"two_tracks"`` for lane_coherence, ``"hitch"`` for hitch_coupling, ``"soil_tire"`` for
soil_compliance; ``requires_channels``: the channel a ``channel_gain:<channel>`` acts on), and
:meth:`~linveh.workbench.hypothesis.Effect.applies_to` decides for any vehicle.
A new effect is one more module here, listed in :data:`linveh.workbench.hypothesis.BUILTIN_EFFECTS`
(a user's own effect lives in the user's code and calls :func:`~linveh.workbench.hypothesis.register`).
"""
