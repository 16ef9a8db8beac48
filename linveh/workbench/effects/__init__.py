"""The effect catalog: one module per physical effect, each one :class:`~linveh.workbench.hypothesis.Effect`
subclass registered under its ``name``.

Modules: ``suspension_friction``, ``tire_envelopment``, ``lane_coherence``, ``input_scale``,
``bump_stop``, ``soil_compliance``, ``hitch_coupling``, ``constant_q_processing``.
A new effect is one more module here, listed in :data:`linveh.workbench.hypothesis.BUILTIN_EFFECTS`
(a user's own effect lives in the user's code and calls :func:`~linveh.workbench.hypothesis.register`).
"""
