"""Left/right profile coherence (every vehicle with two or more tracks).

Physics
-------
The seed's linear truck model assumes uncorrelated left and right tracks; the
measured lanes are correlated (Table A-5: 0.57 hard, 0.29 soft between the outer
lanes). A coherency γ (constant over wavenumber, in [−1, 1]) multiplies the
variance of the mean input (L+R)/2, which drives bounce and pitch, by (1 + γ),
and that of the difference L−R, which drives roll, by (1 − γ) (Table A-6:
γ = +1 gives √2 on bounce RMS and no roll). Applied as the ``coherence``
of :func:`linveh.frequency.predict_psd`.

Applies to: every vehicle with two or more tracks (feature ``"two_tracks"``,
:attr:`linveh.vehicles.Vehicle.n_tracks` >= 2; the coherency is the one
:func:`linveh.frequency.predict_psd` applies between its tracks). The seed's
trailer has one track.

Source: seed Tables A-5 and A-6 and the discussion of roll in Section 5.
Revealed by: ride/psd/rms data with both roll and bounce/pitch channels
(the ratio roll : bounce).
"""

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register


@register
class LaneCoherence(Effect):
    """Constant left/right coherency γ of a vehicle's tracks."""

    name = "lane_coherence"
    reveals = ("psd", "ride", "rms")
    requires = ("two_tracks",)
    summary = "correlated left and right tracks (constant coherency)"

    def params(self):
        return ParameterSet([Parameter("gamma", 0.3, "", "choice: start of fit", min=-1.0, max=1.0, vary=True,
                                       description="left/right coherency (correlation coefficient)")],
                            name=self.name)

    def neutral(self):
        return {"gamma": 0.0}

    def coherence(self, struct, p):
        return float(p["gamma"])
