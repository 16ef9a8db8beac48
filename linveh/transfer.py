"""Road-elevation frequency responses, transfer functions and Bode data.

A linveh model (:func:`linveh.models.model`) has two inputs per tire, the road
elevation ``zr_<tire>`` (in) and its rate ``vr_<tire>`` (in/s), because the tire
damper acts on the road rate. For a road *elevation* input the response is

    H(jw) = H_zr(jw) + jw * H_vr(jw)

(output unit per inch of road elevation: g/in, rad/s^2/in, in/in).

:func:`elevation_response` evaluates it for many frequencies at once (batched
linear solves, no Python loop over frequency); :func:`road_tf` gives one
input-output pair as a :class:`control.TransferFunction`; :func:`bode` returns
a :class:`BodeData` with ``.plot()``.

Examples
--------
>>> import numpy as np
>>> from linveh.transfer import elevation_response
>>> H = elevation_response("trailer", np.array([0.01, 1.95]), outputs=["x_z_b"])
>>> round(float(abs(H[0, 0, 0])), 4)   # quasi-static: the body follows the road
1.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import positive
from .models import output_units, state_space, structure
from .plotstyle import decade_labels, phase_axis, unit_label
from .spectral_inputs import elevation_psd_in2, input_csd

__all__ = ["elevation_response", "road_tf", "road_tfs", "bode", "coupling_check", "CouplingRow", "BodeData", "symmetric_tire_groups", "as_system", "acceleration_output_names"]

_CHUNK = 4096


def _structure_of(vehicle):
    """The VehicleStructure of a structure, a vehicle name, a description path or a Vehicle."""
    return structure(vehicle)


def as_system(sys_or_struct):
    """A named StateSpace from a StateSpace, a VehicleStructure, a vehicle name, a ``.toml``/``.json``
    vehicle description path or a :class:`linveh.vehicles.Vehicle`."""
    import control
    if isinstance(sys_or_struct, control.StateSpace):
        return sys_or_struct
    return state_space(_structure_of(sys_or_struct))


def acceleration_output_names(sys) -> list:
    """Output names of ``sys`` that are not ``x_``, ``susp_`` or ``tire_`` channels."""
    return [o for o in sys.output_labels if not o.startswith(("x_", "susp_", "tire_"))]


def _select(sys, outputs, tires):
    out_labels = list(sys.output_labels)
    in_labels = list(sys.input_labels)
    all_tires = [u[3:] for u in in_labels if u.startswith("zr_")]
    if outputs is None:
        outputs = acceleration_output_names(sys)
    elif isinstance(outputs, str):
        outputs = [outputs]
    if tires is None:
        tires = all_tires
    elif isinstance(tires, str):
        tires = [tires]
    oi = []
    for o in outputs:
        if o not in out_labels:
            raise ValueError(f"outputs: unknown output {o!r}; known: {out_labels}")
        oi.append(out_labels.index(o))
    zi, vi = [], []
    for t in tires:
        if f"zr_{t}" not in in_labels:
            raise ValueError(f"tires: unknown tire {t!r}; known: {all_tires}")
        zi.append(in_labels.index(f"zr_{t}"))
        vi.append(in_labels.index(f"vr_{t}") if f"vr_{t}" in in_labels else None)
    return list(outputs), list(tires), oi, zi, vi


def elevation_response(sys_or_struct, f_hz, outputs=None, tires=None):
    """Complex frequency response to road elevation, vectorized over frequency.

    Parameters
    ----------
    sys_or_struct : control.StateSpace, VehicleStructure, Vehicle, vehicle name or description path
    f_hz : array_like (n_f,)
        Frequencies, Hz (>= 0).
    outputs : list of str, optional
        Output names (default: the acceleration channels).
    tires : list of str, optional
        Tire names (default: all).

    Returns
    -------
    H : ndarray, complex (n_out, n_tire, n_f)
        ``H_zr(jw) + jw H_vr(jw)``, output unit per inch of road elevation.
    """
    sys = as_system(sys_or_struct)
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("f_hz must be a 1-D array of finite frequencies >= 0 Hz")
    outputs, tires, oi, zi, vi = _select(sys, outputs, tires)
    return _response_at_s(sys, 2j * np.pi * f, oi, zi, vi)


def _response_at_s(sys, s, oi, zi, vi):
    """H_zr(s) + s H_vr(s) at complex ``s`` (n_s,) for output/input indices; (n_out, n_tire, n_s)."""
    A, B, C, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    nx = A.shape[0]
    Bz = B[:, zi]
    Bv = np.stack([B[:, j] if j is not None else np.zeros(nx) for j in vi], axis=1)
    Dz = D[np.ix_(oi, zi)]
    Dv = np.stack([D[oi, j] if j is not None else np.zeros(len(oi)) for j in vi], axis=1)
    Cs = C[oi]
    H = np.empty((len(oi), len(zi), s.size), dtype=complex)
    eye = np.eye(nx)
    for k0 in range(0, s.size, _CHUNK):
        sk = s[k0:k0 + _CHUNK]
        rhs = Bz[None, :, :] + sk[:, None, None] * Bv[None, :, :]          # (nf, nx, nt)
        X = np.linalg.solve(sk[:, None, None] * eye[None] - A[None], rhs)  # (nf, nx, nt)
        Hk = np.einsum("ox,fxt->otf", Cs, X)
        Hk += Dz[:, :, None] + Dv[:, :, None] * sk[None, None, :]
        H[:, :, k0:k0 + _CHUNK] = Hk
    return H


def road_tf(vehicle_or_sys, output, tire):
    """Transfer function from the road elevation under ``tire`` to ``output``.

    Parameters
    ----------
    vehicle_or_sys : control.StateSpace, VehicleStructure, Vehicle, vehicle name or description path
    output : str
        Output name, e.g. ``"bounce"`` (g), ``"pitch"`` (rad/s^2).
    tire : str
        Tire name, e.g. ``"fl"`` or ``"tire"``.

    Returns
    -------
    control.TransferFunction
        ``H_zr(s) + s H_vr(s)`` (output unit per inch). Full order (the state
        dimension; no pole-zero cancellation is attempted, so modes that the
        output does not see appear as near-cancelling pairs). It is improper
        (numerator degree = denominator degree + 1) when the output has a
        feedthrough from the road rate, as the trailer ``wheel`` acceleration
        does (the tire damper acts directly on the wheel); such a function is
        fine for frequency evaluation but has no state-space realization.
    """
    import control
    sys = as_system(vehicle_or_sys)
    outputs, tires, oi, zi, vi = _select(sys, [output], [tire])
    A = np.asarray(sys.A, dtype=float)
    nx = A.shape[0]
    lam = np.linalg.eigvals(A)
    den = np.real(np.poly(lam))
    # numerator = den(s) * H(s), a polynomial of degree <= nx + 1: sample it on a
    # circle of radius rho (the geometric mean pole magnitude) and take the FFT,
    # which is well conditioned (no subtraction of nearly equal polynomials).
    rho = float(np.exp(np.mean(np.log(np.abs(lam))))) if nx else 1.0
    N = nx + 2
    z = np.exp(2j * np.pi * np.arange(N) / N)
    sk = rho * z
    vals = np.polyval(den, sk) * _response_at_s(sys, sk, oi, zi, vi)[0, 0]
    c = np.fft.fft(vals) / N                         # ascending coefficients in z
    asc = np.real(c) / rho ** np.arange(N)           # ascending coefficients in s
    scale = np.max(np.abs(asc)) if np.any(asc) else 1.0
    asc[np.abs(np.real(c)) < 1e-12 * np.max(np.abs(c))] = 0.0
    total = np.trim_zeros(asc[::-1], "f")
    if total.size == 0:
        total = np.array([0.0])
    del scale
    return control.TransferFunction(total, den, inputs=f"z_{tire}", outputs=output,
                                    name=f"{output}_from_{tire}")


def road_tfs(vehicle_or_sys, outputs=None, tires=None) -> dict:
    """All road-elevation transfer functions of a vehicle, ``{(output, tire): TransferFunction}``.

    Default: the acceleration channels and every tire (truck: 3 x 4 = 12;
    trailer: 3). See :func:`road_tf`.
    """
    sys = as_system(vehicle_or_sys)
    outputs, tires, _, _, _ = _select(sys, outputs, tires)
    return {(o, t): road_tf(sys, o, t) for o in outputs for t in tires}


@dataclass
class BodeData:
    """Road-elevation Bode data.

    Attributes
    ----------
    f_hz : ndarray (n_f,)
    magnitude : ndarray (n_out, n_tire, n_f)
        |H|, output unit per inch of road elevation (``units[i]`` + "/in").
    phase_deg : ndarray (n_out, n_tire, n_f)
        Unwrapped phase, degrees, shifted by whole turns so that each curve
        starts in (-90, 270] (an acceleration per elevation starts near 0 or 180
        deg: quasi-static, a = -w^2 z).
    outputs, tires, units : list of str
    vehicle : str
    """

    f_hz: np.ndarray
    magnitude: np.ndarray
    phase_deg: np.ndarray
    outputs: list
    tires: list
    units: list
    vehicle: str = ""

    def plot(self, output=None, tire=None, fig=None, labels=None):
        """Magnitude (log) and phase panels against frequency (Hz, log), one column per output.

        Parameters
        ----------
        output : str or list of str, optional
            Outputs to draw (default all), one column each.
        tire : str or list of str, optional
            Tires to draw (default all), one curve each.
        fig : matplotlib.figure.Figure, optional
        labels : dict, optional
            Legend label per tire (default ``"tire <name>"``), e.g. to say that a
            curve stands for two tires equal by symmetry.

        Returns
        -------
        matplotlib.figure.Figure
            Magnitude in output unit per inch of road elevation; phase in degrees
            with ticks on multiples of 90°. With several tires the legend sits
            above the panels, off the data.
        """
        from matplotlib.figure import Figure
        outs = self.outputs if output is None else ([output] if isinstance(output, str) else list(output))
        trs = self.tires if tire is None else ([tire] if isinstance(tire, str) else list(tire))
        for o in outs:
            if o not in self.outputs:
                raise ValueError(f"output: unknown {o!r}; known: {self.outputs}")
        for t in trs:
            if t not in self.tires:
                raise ValueError(f"tire: unknown {t!r}; known: {self.tires}")
        labels = labels or {}
        fig = fig or Figure(figsize=(3.6 * len(outs), 5.0))
        axes = fig.subplots(2, len(outs), squeeze=False, sharex=True)
        for j, o in enumerate(outs):
            io = self.outputs.index(o)
            unit = unit_label(self.units[io])
            for t in trs:
                it = self.tires.index(t)
                lab = labels.get(t, f"tire {t}")
                axes[0, j].loglog(self.f_hz, self.magnitude[io, it], lw=1.0, label=lab)
                axes[1, j].semilogx(self.f_hz, self.phase_deg[io, it], lw=1.0, label=lab)
            title = f"{self.vehicle} {o}".strip() + (
                (", tire input" if trs[0] == "tire" else f", tire {trs[0]}") if len(trs) == 1 else "")
            axes[0, j].set_title(title, fontsize=9)
            axes[0, j].set_ylabel(f"|{o}| / road elevation ({unit}/in)", fontsize=8)
            phase_axis(axes[1, j], fontsize=8)
            axes[1, j].set_xlabel("frequency (Hz)")
            for ax in axes[:, j]:
                ax.grid(True, which="major", alpha=0.3)
                ax.tick_params(labelsize=7)
                decade_labels(ax)
        fig.subplots_adjust(left=0.09, right=0.98, bottom=0.1, top=0.86 if len(trs) > 1 else 0.93,
                            wspace=0.38, hspace=0.08)
        if len(trs) > 1:
            h, lab = axes[0, 0].get_legend_handles_labels()
            fig.legend(h, lab, loc="upper center", ncol=len(trs), fontsize=8, frameon=False)
        return fig


def symmetric_tire_groups(bd, rtol=1e-9):
    """Tires whose road-elevation responses are equal up to sign, grouped (list of tuples, tire order).

    Two tires fall in one group when, for every output of ``bd``, their
    magnitudes agree within ``rtol`` (relative) and their phases differ by a
    multiple of 180° (within 1e-6 deg): e.g. the symmetric truck's fl and fr
    (bounce and pitch equal, roll opposite). Used to draw each distinct input once.

    Parameters
    ----------
    bd : BodeData
    rtol : float
        Relative tolerance on the magnitudes.

    Returns
    -------
    list of tuple of str
    """
    groups = []
    for it, t in enumerate(bd.tires):
        for g in groups:
            i0 = bd.tires.index(g[0])
            m0, m1 = bd.magnitude[:, i0], bd.magnitude[:, it]
            dph = (bd.phase_deg[:, it] - bd.phase_deg[:, i0]) % 180.0
            same_mag = all(np.allclose(m1[o], m0[o], rtol=rtol, atol=rtol * float(np.max(m0[o], initial=0.0)))
                           for o in range(m0.shape[0]))
            if same_mag and np.all(np.minimum(dph, 180.0 - dph) < 1e-6):
                g.append(t)
                break
        else:
            groups.append([t])
    return [tuple(g) for g in groups]


def bode(vehicle_or_struct, f_hz=None, outputs=None, tires=None):
    """Bode data of the road-elevation responses of a vehicle.

    Parameters
    ----------
    vehicle_or_struct : str, path, Vehicle, VehicleStructure or control.StateSpace
    f_hz : array_like, optional
        Frequencies, Hz (default 600 log-spaced points, 0.1 to 50 Hz).
    outputs, tires : list of str, optional
        Default: the acceleration outputs and all tires.

    Returns
    -------
    BodeData
    """
    sys = as_system(vehicle_or_struct)
    f = np.logspace(-1, np.log10(50.0), 600) if f_hz is None else np.asarray(f_hz, dtype=float)
    outputs, tires, _, _, _ = _select(sys, outputs, tires)
    H = elevation_response(sys, f, outputs, tires)
    units = _units(vehicle_or_struct, sys, outputs)
    ph = np.degrees(np.unwrap(np.angle(H), axis=-1))
    if ph.shape[-1]:       # whole turns so that each curve starts in (-90, 270] deg
        ph = ph - 360.0 * np.ceil((ph[..., :1] - 270.0) / 360.0)
    return BodeData(f_hz=f, magnitude=np.abs(H), phase_deg=ph,
                    outputs=outputs, tires=tires, units=units, vehicle=str(sys.name or ""))


def _units(vehicle_or_struct, sys, outputs):
    import control
    try:
        u = output_units(_structure_of(vehicle_or_struct if not isinstance(vehicle_or_struct, control.StateSpace)
                                       else sys.name))
    except ValueError:
        u = {}
    return [u.get(o, "?") for o in outputs]


# --------------------------------------------------------------------------- coupling check
@dataclass
class CouplingRow:
    """One channel of :func:`coupling_check` (RMS in g or rad/s^2)."""

    vehicle: str
    channel: str
    unit: str
    rms_alone: float
    rms_coupled: float
    rms_from_other: float

    @property
    def change_pct(self) -> float:
        """Change of the predicted RMS when the vehicles are tied together, %."""
        return 100.0 * (self.rms_coupled / self.rms_alone - 1.0)

    @property
    def other_share_pct(self) -> float:
        """RMS caused by the other vehicle's road inputs alone, % of ``rms_alone``."""
        return 100.0 * self.rms_from_other / self.rms_alone


def _band_rms(H, S_u, G, f):
    """sqrt(int diag(H S_u H^H) G df): H (no, nt, nf), S_u (nf, nt, nt), G (nf,)."""
    Y = np.einsum("otf,fts,osf->of", H, S_u, np.conj(H)).real
    return np.sqrt(np.trapezoid(Y * G[None, :], f, axis=-1))


def coupling_check(speed_mph=3.0, C_ft=0.000232, band_hz=(0.318, 31.8), n_f=8000, params=None):
    """Truck-trailer coupling check of Appendix D on the coupled (tow-arm) model.

    The seed tied the two vehicles together, shook one and observed the other,
    and found "less than 1% change in predicted values". linveh computes, for
    the road spectrum G(f) = 144 C V / f^2 in^2/Hz on every lane (left and right
    truck lanes and the trailer lane mutually uncorrelated; the truck's rear
    tires see the front inputs delayed by wheelbase/V, via
    :func:`linveh.spectral_inputs.input_csd`), the band RMS of each seed channel

    * ``rms_alone``: the vehicle alone (truck; trailer with its hitch fixed);
    * ``rms_coupled``: in the coupled model with all five tires driven;
    * ``rms_from_other``: in the coupled model driven only by the *other*
      vehicle's tires (shake the truck, watch the trailer and vice versa).

    Parameters
    ----------
    speed_mph : float
        Speed, mph (> 0). The percentages do not depend on ``C_ft`` (linear model).
    C_ft : float
        Roughness coefficient, ft (> 0).
    band_hz : (float, float)
        Integration band, Hz (default the seed's 0.318-31.8 Hz).
    n_f : int
        Number of linearly spaced frequencies in the band.
    params : optional
        Parameters of the coupled model (see :func:`linveh.models.structure`,
        vehicle ``"truck_trailer"``); the stand-alone models use the same values.

    Returns
    -------
    list of CouplingRow
    """
    speed_mph = positive(speed_mph, "speed_mph", "mph")
    C_ft = positive(C_ft, "C_ft", "ft")
    lo, hi = band_hz
    if not (0 < lo < hi):
        raise ValueError(f"band_hz must be (lo, hi) with 0 < lo < hi, got {band_hz!r}")
    cp = structure("truck_trailer", params)
    pv = cp.params.values()
    truck_p = {k: v for k, v in pv.items() if not k.startswith("trailer_") and k != "hitch_behind_rear_axle"}
    trailer_p = {k[8:]: v for k, v in pv.items() if k.startswith("trailer_")}
    trailer_p["g"] = pv["g"]
    tk = structure("truck", truck_p)
    tr = structure("trailer", trailer_p)
    f = np.linspace(lo, hi, int(n_f))
    G = elevation_psd_in2(C_ft, speed_mph, f)
    S_cp = input_csd(f, speed_mph, cp.tire_x_in, cp.tire_y_in)
    H_cp = elevation_response(cp, f, outputs=list(cp.outputs))
    is_trailer_tire = np.array([t == "trailer" for t in cp.tires])
    rms_all = _band_rms(H_cp, S_cp, G, f)
    rms_truck_in = _band_rms(H_cp * (~is_trailer_tire)[None, :, None], S_cp, G, f)
    rms_trailer_in = _band_rms(H_cp * is_trailer_tire[None, :, None], S_cp, G, f)
    rms_tk = _band_rms(elevation_response(tk, f), input_csd(f, speed_mph, tk.tire_x_in, tk.tire_y_in), G, f)
    rms_tr = _band_rms(elevation_response(tr, f), input_csd(f, speed_mph, tr.tire_x_in, tr.tire_y_in), G, f)
    rows = []
    names = list(cp.outputs)
    for k, ch in enumerate(tk.outputs):
        i = names.index(f"truck_{ch}")
        rows.append(CouplingRow("truck", ch, tk.outputs[ch][1], float(rms_tk[k]), float(rms_all[i]),
                                float(rms_trailer_in[i])))
    for k, ch in enumerate(tr.outputs):
        i = names.index(f"trailer_{ch}")
        rows.append(CouplingRow("trailer", ch, tr.outputs[ch][1], float(rms_tr[k]), float(rms_all[i]),
                                float(rms_truck_in[i])))
    return rows
