"""Shake-test plots: measured points against model curves (the seed's Figures 10-18).

One column per channel; per driven input two rows, magnitude (gain, log-log) and
phase (deg, log frequency, ticks on multiples of 90°). Levels are distinguished by
colour and marker; the legend sits above the panels. Phases are unwrapped per curve
and shifted by whole turns to start in (-270, 90] deg.
"""

from __future__ import annotations

from linveh.shake.figure import shake_figure
from linveh.shake.result import ShakeResult

__all__ = ["plot_shake"]


def plot_shake(measured, model=None, *, vehicle=None, channels=None, inputs=None, title=None,
               phase=True, figsize_per_panel=(4.2, 3.0)):
    """Measured (or simulated) shake gains as points, model results as curves.

    Parameters
    ----------
    measured : ShakeResult or str or Path
        Points (a shake CSV path is read with :meth:`ShakeResult.from_csv`).
    model : None, ShakeResult, dict[str, ShakeResult], control.StateSpace, VehicleStructure, "linear", or list
        Curves: a ShakeResult is drawn per level in the level's colour; a linear
        model (or ``"linear"`` for the vehicle's default) as one black curve from
        its frequency response.
    vehicle : str, optional
        Vehicle for ``"linear"`` (default: from ``measured.meta`` or the inputs).
    channels, inputs : sequence of str, optional
        Subsets to draw (default: all present).
    title : str, optional
    phase : bool
        Draw the phase rows (only where phase is known).

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not isinstance(measured, ShakeResult):
        measured = ShakeResult.from_csv(measured)
    return shake_figure(measured, model, vehicle=vehicle, channels=channels, inputs=inputs, title=title,
                        phase=phase, figsize_per_panel=figsize_per_panel)
