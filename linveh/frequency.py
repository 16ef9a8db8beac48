"""Frequency-domain random response (the seed's Appendix D): output PSDs and RMS.

The seed turns a roughness coefficient C and a speed into output PSDs (Figures
D-3 to D-11) and RMS accelerations (Table D-5, the "Linear Model" rows of
Table 4). linveh does the same with the models of :mod:`linveh.models`:

    S_y(f) = H(f) · S_u(f) · H(f)ᴴ,     RMS² = ∫_band S_y(f) df,

where H(f) (output per inch of road elevation under each tire) comes from a
cached modal decomposition of the structure (:class:`FrequencyModel`), and S_u is
the tires' input cross-spectral matrix of :mod:`linveh.spectral_inputs`
(G(f) = C·V/f², rear tires delayed by wheelbase/V, left/right coherence γ).

Choices (and why)
-----------------
* **H from the structure, modally.** The state matrix A of (q, q̇) is diagonalized
  once per parameter set; H(jω) = [D₀ + Σ_k λ_k² R_k/(jω − λ_k)]·(k_t + jω c_t),
  an einsum over frequency (no Python loop per frequency). The λ² form avoids
  the cancellation of ω²·Σ R_k/(jω − λ_k) for accelerations (Σ R_k = 0 and
  Σ λ_k R_k = M⁻¹Tᵀ exactly). It equals ``control.frequency_response`` of
  ``linveh.models.model`` (tested). If the eigenvectors are ill-conditioned
  (cond > 1e8) a batched direct solve is used instead.
* **Default frequency grid** (:func:`default_grid`): log-spaced, 400 points per
  decade across the band (0.58 % spacing: a resonance with damping ratio ≥ 0.02
  gets ≥ 3 points in its half-power width), merged with a linear grid fine enough
  for 16 points per period of the wheelbase-lag ripple (period V/wheelbase in Hz:
  0.47 Hz at 3 mph for the M37). The band edges are grid points; integration is
  the trapezoidal rule. A test checks that doubling both densities changes no
  RMS by more than 0.1 %.
* **Arrays of C and speed.** Output PSDs are linear in C, so arrays of C cost
  nothing extra (RMS ∝ √C at fixed speed). Speeds are sorted into bands
  [V₀, 2·V₀) (:meth:`FrequencyModel.sweep_mean_square_unit_C`); each band shares
  the default grid of its slowest speed V₀ (so every speed in it gets the 400 log
  points per decade and 16–32 points per lag period) and one evaluation of H on
  it. A single speed gets exactly its own default grid. On a grid, the mean square
  is reduced to a few frequency kernels per tire-position lag d (truck: 0 and
  ±wheelbase), PSD = G·Σ_d Re(E_d·K_d) with E_d = e^(−j2πf·d/V), so that all speeds
  of a band are one (speed × frequency) array of E_d (times γ(Ω) and |F(Ω)|² where
  those are given) and one matrix product with the kernels
  (:meth:`FrequencyModel.mean_square_unit_C`). 200 truck speeds (1–30 mph) take
  15–25 ms on the 2-core test machine, 9–13× faster than 200 one-speed calls
  (``benchmarks/bench_frequency.py``), and equal them within 1e-4 (tested ≤ 0.1 %
  for 1–30 mph, both vehicles, coherence 0, 0.5 and a callable).
* **Small BLAS products.** Matrix products are split into row blocks below
  OpenBLAS's threading threshold (:func:`_matmul`): on a loaded 2-core machine a
  threaded (4006×14)·(14×12) product took ~8 ms instead of 0.07 ms.
* **H·S_u·Hᴴ without the 4×4 matrix.** S_u[i, j] = Γ(track_i, track_j)·
  e^(−jω(τ_i − τ_j)), so diag(H·S_u·Hᴴ) = Σ_ab Γ_ab·Y_a·Y_b* with the per-track
  sums Y_t = Σ_{i on t} H_i·e^(−jωτ_i): nout·ntire work per frequency and speed.
  It equals the explicit einsum with :func:`linveh.spectral_inputs.input_csd`
  (tested; :meth:`FrequencyModel.output_psd` keeps the explicit form).
* Units: C in ft, speed in mph (the seed's); vehicle in in, lb, s; PSDs in g²/Hz
  (bounce, wheel) and (rad/s²)²/Hz (pitch, roll); RMS in g and rad/s².
"""

from __future__ import annotations

import hashlib
import numbers
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from linveh._validate import (ArgumentError, ArgumentTypeError, FREQ_HZ_LIMITS, MAX_SAMPLES,
                              C_FT_LIMITS, SPEED_MPH_LIMITS, fmt, positive_array, roughness_C, speed_mph as
                              _check_speed)

from .spectral_inputs import coherence_function, sorted_unique, tire_tracks
from .vehicles import get_vehicle
from .weighting import weighted_rms
from .units import IN_PER_FT, mph_to_ft_s
from . import models
from ._frame import to_frame

__all__ = ["FrequencyModel", "frequency_model", "default_grid", "PredictedPSD",
           "predict_psd", "predict_rms", "SEED_BAND_HZ", "VEHICLES"]

#: The seed's analysis band, ω = 2 to 200 rad/s (Appendix C), as given in the issue (Hz).
SEED_BAND_HZ = (0.318, 31.8)
#: The seed's two vehicles (kept for compatibility; every analysis takes any vehicle of
#: :func:`linveh.vehicles.get_vehicle`).
VEHICLES = ("trailer", "truck")

_PSD_UNIT = {"g": "g^2/Hz", "rad/s^2": "(rad/s^2)^2/Hz", "rad/s²": "(rad/s^2)^2/Hz", "in/s^2": "(in/s^2)^2/Hz"}


# ----------------------------------------------------------------------------- model
#: Largest M·N·K of one matrix product in :func:`_matmul`: OpenBLAS runs smaller products
#: on one thread (its threshold is 4·65536); a threaded product of this size waits for a
#: second core and took 4-8 ms instead of 0.07 ms on a loaded 2-core machine.
_BLAS_ONE_THREAD_MNK = 1 << 15


def _matmul(A, B):
    """A @ B for 2-D arrays, in row blocks small enough for single-threaded BLAS."""
    m, k = A.shape
    n = B.shape[1]
    rows = max(1, _BLAS_ONE_THREAD_MNK // max(1, k * n))
    if m <= rows:
        return A @ B
    out = np.empty((m, n), dtype=np.result_type(A, B))
    for i in range(0, m, rows):
        np.matmul(A[i:i + rows], B, out=out[i:i + rows])
    return out


class FrequencyModel:
    """Road-elevation frequency responses of a :class:`~linveh.models.VehicleStructure`.

    Built once per parameter set (eigen-decomposition of the 2n-state matrix),
    then evaluated at any frequencies by array operations (no loop per frequency).

    Parameters
    ----------
    structure : VehicleStructure
        Vehicle as force elements (see ``ARCHITECTURE.md``): M, S, k_susp, c_susp,
        T, k_tire, c_tire, tire_x_in, tire_y_in, outputs.

    Attributes
    ----------
    outputs : tuple of str
        Acceleration output names (the structure's ``outputs``, e.g. bounce, pitch, roll).
    units : dict
        Output name -> unit (``"g"`` or ``"rad/s^2"``).
    tires : tuple of str
        Input tire names.
    poles : ndarray
        The 2n eigenvalues (1/s).
    """

    def __init__(self, structure):
        self.structure = structure
        M = np.asarray(structure.M, dtype=float)
        S = np.atleast_2d(np.asarray(structure.S, dtype=float))
        T = np.atleast_2d(np.asarray(structure.T, dtype=float))
        ks, cs = np.asarray(structure.k_susp, float), np.asarray(structure.c_susp, float)
        kt, ct = np.asarray(structure.k_tire, float), np.asarray(structure.c_tire, float)
        n = M.shape[0]
        # K = SᵀK_sS + TᵀK_tT and C likewise (ARCHITECTURE.md); VehicleStructure has them as properties
        K = np.asarray(structure.K, float) if hasattr(structure, "K") else \
            S.T @ (ks[:, None] * S) + T.T @ (kt[:, None] * T)
        Cd = np.asarray(structure.C, float) if hasattr(structure, "C") else \
            S.T @ (cs[:, None] * S) + T.T @ (ct[:, None] * T)
        if not (np.all(np.isfinite(M)) and np.all(np.isfinite(K)) and np.all(np.isfinite(Cd))):
            raise ArgumentError("structure: the mass, stiffness or damping matrix is not finite")
        try:
            Minv = np.linalg.inv(M)
        except np.linalg.LinAlgError:
            raise ArgumentError("structure: the mass matrix is singular (a dof without mass)") from None
        self.M, self.K, self.C, self.T = M, K, Cd, T
        self.k_tire, self.c_tire = kt, ct
        self.tires = tuple(structure.tires)
        self.tire_x_in = np.asarray(structure.tire_x_in, dtype=float)
        self.tire_y_in = np.asarray(structure.tire_y_in, dtype=float)
        names, rows, units = [], [], {}
        for name, spec in structure.outputs.items():
            row, unit, scale = spec
            names.append(name)
            rows.append(np.asarray(row, dtype=float) * float(scale))
            units[name] = unit
        self.outputs = tuple(names)
        self.units = units
        O = np.vstack(rows)                                       # (nout, n), per in/s² of q̈
        self._O = O
        with np.errstate(over="ignore", invalid="ignore"):
            A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ Cd]])
        if not np.all(np.isfinite(A)):
            raise ArgumentError("structure: the state matrix is not finite (masses too small or stiffnesses "
                                "too large for float64)")
        lam, V = np.linalg.eig(A)
        if np.any(lam.real >= 0):
            bad = ", ".join(f"{complex(p):.4g}" for p in lam[lam.real >= 0][:4])
            raise ArgumentError("structure: the linear model is not asymptotically stable "
                                f"(poles {bad}; check the dampings of params); no stationary random "
                                "response exists")
        self.poles = lam
        # tires grouped by longitudinal position p (lag) and track t (lateral position)
        xs, p_idx = np.unique(np.round(self.tire_x_in, 9), return_inverse=True)
        tr = tire_tracks(self.tire_y_in)
        nt = self.tire_x_in.size
        self._x_pos_in = xs
        self._n_tracks = int(tr.max()) + 1
        self._sel = np.zeros((xs.size, self._n_tracks, nt))
        self._sel[p_idx, tr, np.arange(nt)] = 1.0
        self._MinvTt = Minv @ T.T
        self._modal = np.linalg.cond(V) < 1e8
        if self._modal:
            W = np.linalg.inv(V)
            Gm = W[:, n:] @ self._MinvTt                          # (2n, nt)
            OF = O @ V[:n, :]                                     # (nout, 2n)
            self._R2 = OF[:, :, None] * Gm[None, :, :] * (lam ** 2)[None, :, None]
            # (2n, nout·nt) for one matrix product per frequency grid
            self._R2k = np.ascontiguousarray(self._R2.transpose(1, 0, 2).reshape(2 * n, -1))
            self._D0 = O @ self._MinvTt                           # (nout, nt)

    def response(self, f_hz, method=None):
        """Acceleration per unit road elevation, H(f).

        Parameters
        ----------
        f_hz : array_like, shape (nf,)
            Frequencies (Hz), ≥ 0.
        method : {"modal", "direct"}, optional
            Modal sum (default when the eigenvectors are well conditioned) or a
            batched solve of (K − ω²M + jωC) q = Tᵀ(k_t + jω c_t).

        Returns
        -------
        ndarray, complex, shape (nf, nout, nt)
            Output (g or rad/s²) per inch of elevation under each tire.
        """
        f = np.asarray(f_hz, dtype=float).ravel()
        w = 2 * np.pi * f
        tire = self.k_tire[None, :] + 1j * w[:, None] * self.c_tire[None, :]      # (nf, nt)
        method = method or ("modal" if self._modal else "direct")
        if method == "modal":
            if not self._modal:
                raise ArgumentError("method: 'modal' unavailable, eigenvectors are ill-conditioned")
            P = 1.0 / (1j * w[:, None] - self.poles[None, :])                    # (nf, 2n)
            H = _matmul(P, self._R2k).reshape((f.size,) + self._D0.shape) + self._D0[None]
        elif method == "direct":
            Z = (self.K[None] - (w ** 2)[:, None, None] * self.M[None]
                 + 1j * w[:, None, None] * self.C[None])
            q = np.linalg.solve(Z, np.broadcast_to(self.T.T, (f.size,) + self.T.T.shape))
            H = -(w ** 2)[:, None, None] * np.einsum("on,fni->foi", self._O, q)
            return H * tire[:, None, :]
        else:
            raise ArgumentError(f"method: expected 'modal' or 'direct', got {method!r}")
        return H * tire[:, None, :]

    def feedthrough(self):
        """Direct feedthrough of road *velocity* to each output, per in/s (output unit).

        An output with a non-zero row here (e.g. the trailer ``wheel``, through the
        tire damping) has a PSD that tends to a constant at high frequency under the
        seed's road (white road velocity), so its variance over all frequencies is infinite.

        Returns
        -------
        dict
            Output name -> ndarray (nt,) of feedthrough gains.
        """
        D = self._O @ self._MinvTt * self.c_tire[None, :]
        return {name: D[i] for i, name in enumerate(self.outputs)}

    def output_psd(self, f_hz, Su):
        """Output PSDs, diag(H·S_u·Hᴴ), for a given input cross-spectral matrix.

        Parameters
        ----------
        f_hz : array_like, shape (nf,)
            Frequencies (Hz).
        Su : ndarray, shape (nf, nt, nt)
            Input cross-spectral matrix (in²/Hz).

        Returns
        -------
        ndarray, shape (nf, nout)
            One-sided PSDs (output unit²/Hz).
        """
        H = self.response(f_hz)
        return np.einsum("foi,fij,foj->fo", H, Su, np.conj(H)).real

    def track_response(self, f_hz):
        """H summed over the tires sharing a longitudinal position and a track.

        Returns
        -------
        ndarray, complex, shape (nf, nout, npos, ntracks)
            Output per inch of elevation (g or rad/s² per in).
        """
        H = self.response(f_hz)                                            # (nf, nout, nt)
        sel = self._sel.reshape(-1, self._sel.shape[-1]).T                 # (nt, npos·ntr)
        return _matmul(H.reshape(-1, H.shape[-1]), sel).reshape(H.shape[:2] + self._sel.shape[:2])

    def _psd_speeds(self, f, Hpt, speeds_mph, coherence, input_filter):
        """Output PSDs (ns, nf, nout) for C = 1 ft at each speed.

        With Y_t = Σ_{i on track t} H_i·e^(−j2πf·x_i/V) (the lag applied per tire),
        S_y = Σ_ab Γ_ab·Y_a·Y_b*·G, Γ_aa = 1, Γ_ab = γ(Ω) for track a left of b and γ*
        the other way: the same as H·S_u·Hᴴ with S_u of
        :func:`linveh.spectral_inputs.input_csd` (tested), at nout·ntire cost per
        frequency and speed.
        """
        v = mph_to_ft_s(np.asarray(speeds_mph, dtype=float))[:, None]     # ft/s, (ns, 1)
        omega = f[None, :] / v                                             # cycles/ft, (ns, nf)
        Y = np.zeros((v.size,) + Hpt.shape[:2] + Hpt.shape[3:], dtype=complex)  # (ns, nf, nout, ntr)
        for p, x_in in enumerate(self._x_pos_in):                          # a few positions
            if x_in == 0.0:
                Y += Hpt[None, :, :, p, :]
            else:
                arg = (-2 * np.pi * x_in / IN_PER_FT) * omega              # (ns, nf)
                Y += (np.cos(arg) + 1j * np.sin(arg))[:, :, None, None] * Hpt[None, :, :, p, :]
        P = (Y.real ** 2 + Y.imag ** 2).sum(axis=-1)
        if self._n_tracks > 1:
            _check_many_tracks(coherence, self._n_tracks)
            gfun = coherence_function(coherence)
            if gfun is not None:
                g = np.asarray(gfun(omega), dtype=complex).reshape(omega.shape)[:, :, None]
                for a in range(self._n_tracks):
                    for b in range(a + 1, self._n_tracks):
                        P += 2.0 * (g * Y[..., a] * np.conj(Y[..., b])).real
        G = (IN_PER_FT ** 2) * v / f[None, :] ** 2                         # in²/Hz for C = 1 ft
        if input_filter is not None:
            if not callable(input_filter):
                raise ArgumentError("input_filter: expected a callable of wavenumber (cycles/ft), "
                                    f"got {input_filter!r}")
            G = G * _filter_gain2(input_filter, omega)
        # S_u is positive semidefinite (|γ| ≤ 1 is checked): negative values are round-off.
        return np.maximum(P, 0.0) * G[:, :, None]

    def psd_unit_C(self, f_hz, speed_mph, coherence=0.0, input_filter=None):
        """Output PSDs for C = 1 ft (they scale linearly with C).

        Parameters
        ----------
        f_hz : ndarray, shape (nf,)
            Frequencies (Hz).
        speed_mph : float
            Speed (mph).
        coherence, input_filter
            See :func:`predict_psd`.

        Returns
        -------
        ndarray, shape (nf, nout)
            PSDs (output unit²/Hz) per ft of C.
        """
        f = np.asarray(f_hz, dtype=float)
        return self._psd_speeds(f, self.track_response(f), [float(speed_mph)], coherence,
                                input_filter)[0]

    def _lag_kernels(self, Hpt, gamma):
        """Speed-independent kernels of the output PSD, grouped by tire-position lag.

        With Y_t = Σ_p H_pt·E_p (E_p = e^(−j2πf·x_p/V)), the PSD per unit G is
        Σ_t |Y_t|² + Σ_(a<b) 2·Re(γ·Y_a·Y_b*) = Σ_d Re(E_d·A_d) + Σ_d 2·Re(γ·E_d·B_d),
        d = x_p − x_q (in), A_d = Σ_(p,q: d) Σ_t H_pt·H_qt*, B_d = Σ_(p,q: d) Σ_(a<b) H_pa·H_qb*.

        Parameters
        ----------
        Hpt : ndarray, complex, shape (nf, nout, npos, ntr)
            :meth:`track_response`.
        gamma : complex, None or "callable"
            Constant coherence (folded into the static kernels), None (no cross
            terms) or ``"callable"`` (cross kernels returned separately).

        Returns
        -------
        static : dict
            Lag d ≥ 0 (in) -> K_d (nf, nout); the PSD term is Re(E_d·K_d), the ±d
            pairs combined (E_(−d) = E_d*).
        cross : dict
            Lag d (in, any sign) -> 2·B_d (nf, nout), to be multiplied by γ(Ω)·E_d
            (only for a callable coherence; empty otherwise).
        """
        npos, ntr = Hpt.shape[2], Hpt.shape[3]
        H = [[np.ascontiguousarray(Hpt[:, :, p, t]) for t in range(ntr)] for p in range(npos)]
        Hc = [[np.conj(h) for h in row] for row in H]
        A, B = {}, {}
        for p in range(npos):
            for q in range(npos):
                d = round(float(self._x_pos_in[p] - self._x_pos_in[q]), 9)
                if d >= 0:     # A_qp = A_pq*: the pairs of lag −d are the conjugates
                    a_pq = sum(H[p][t] * Hc[q][t] for t in range(ntr))
                    A[d] = A[d] + a_pq if d in A else a_pq
                if ntr > 1 and gamma is not None:
                    b_pq = sum(H[p][a] * Hc[q][b] for a in range(ntr) for b in range(a + 1, ntr))
                    B[d] = B[d] + b_pq if d in B else b_pq
        static, cross = {}, {}
        for d, a in A.items():
            k = a if d == 0 else 2.0 * a                                   # A_d + (A_(−d))*
            if B and gamma != "callable":
                k = k + (2 * gamma * B[d] if d == 0 else
                         2 * gamma * B[d] + np.conj(2 * gamma * B[-d]))
            static[d] = k
        if gamma == "callable":
            cross = {d: 2.0 * b for d, b in B.items()}
        return static, cross

    def mean_square_unit_C(self, f_hz, speeds_mph, coherence=0.0, input_filter=None):
        """Band mean squares for C = 1 ft at many speeds on one grid (trapezoidal rule).

        The structure's response H(f) is evaluated once on ``f_hz``; everything
        that depends only on frequency is reduced to a few kernels per tire-position
        lag d (:meth:`_lag_kernels`; for the truck d = 0 and ±wheelbase), so that

            MS(V) = 144·V·Σ_d Re( Z_d(V, f) @ [w(f)/f² · K_d(f)] ),
            Z_d = |F(Ω)|²·e^(−j2πf·d/V)  (and ·γ(Ω) for the cross kernels),

        with w the trapezoid weights and Ω = f/V. Only Z is a (speed × frequency)
        array; each block of speeds is one product with BLAS. Without lag, input
        filter or callable coherence nothing depends on speed but the factor V.
        Equal to integrating :meth:`psd_unit_C` on the same grid (tested, 1e-9).

        Parameters
        ----------
        f_hz : ndarray, shape (nf,)
            Grid (Hz), increasing; its ends are the band edges. It must resolve the
            lag ripple of the slowest speed (see :func:`default_grid`).
        speeds_mph : ndarray, shape (ns,)
            Speeds (mph), > 0.
        coherence, input_filter
            See :func:`predict_psd`.

        Returns
        -------
        ndarray, shape (ns, nout)
            ∫ PSD df (output unit²) per ft of C.
        """
        f = np.asarray(f_hz, dtype=float).ravel()
        sp = np.atleast_1d(np.asarray(speeds_mph, dtype=float)).ravel()
        if sp.size == 0 or not np.all(np.isfinite(sp)) or np.any(sp <= 0):
            raise ArgumentError(f"speeds_mph: expected speeds > 0 mph, got {fmt(speeds_mph)}")
        v = mph_to_ft_s(sp)                                                # ft/s, (ns,)
        if self._n_tracks > 2:
            _check_many_tracks(coherence, self._n_tracks)
        gfun = coherence_function(coherence) if self._n_tracks > 1 else None
        if gfun is None:
            gamma = None
        elif isinstance(coherence, numbers.Number):
            gamma = complex(coherence) if isinstance(coherence, complex) else float(coherence)
        else:
            gamma = "callable"
        if input_filter is not None and not callable(input_filter):
            raise ArgumentError("input_filter: expected a callable of wavenumber (cycles/ft), "
                                f"got {input_filter!r}")
        static, cross = self._lag_kernels(self.track_response(f), gamma)
        q = np.zeros(f.size)                                               # trapezoid weights
        q[1:] += 0.5 * np.diff(f)
        q[:-1] += 0.5 * np.diff(f)
        wq = (q * IN_PER_FT ** 2 / f ** 2)[:, None]                        # in²/Hz per (ft·ft/s)
        static = {d: wq * k for d, k in static.items()}
        cross = {d: wq * k for d, k in cross.items()}
        nout = len(self.outputs)
        if input_filter is None and not cross and set(static) <= {0.0}:
            return v[:, None] * static[0.0].sum(axis=0).real[None, :]
        out = np.empty((v.size, nout))
        rows = max(1, (1 << 16) // f.size)                                 # (speed, f) blocks
        for k0 in range(0, v.size, rows):
            vb = v[k0:k0 + rows]
            omega = f[None, :] / vb[:, None]                               # cycles/ft, (nb, nf)
            W = None if input_filter is None else _filter_gain2(input_filter, omega)
            E = {0.0: None}
            for d in set(static) | {abs(d) for d in cross}:
                if d != 0.0:
                    arg = (-2 * np.pi * d / IN_PER_FT) * omega
                    E[d] = np.cos(arg) + 1j * np.sin(arg)
            acc = np.zeros((vb.size, nout))
            for d, K in static.items():
                Z = E[d] if W is None or E[d] is None else E[d] * W
                if Z is None:
                    Z = W
                acc += K.sum(axis=0).real[None, :] if Z is None else _matmul(Z, K).real
            if cross:
                g = np.asarray(gfun(omega), dtype=complex).reshape(omega.shape)
                if W is not None:
                    g = g * W
                for d, K in cross.items():
                    Ed = E[abs(d)]
                    Z = g if Ed is None else g * (Ed if d > 0 else np.conj(Ed))
                    acc += _matmul(Z, K).real
            out[k0:k0 + rows] = vb[:, None] * acc
        # S_u is positive semidefinite: a negative mean square is round-off of an exactly
        # cancelled output (e.g. roll at coherence 1).
        return np.maximum(out, 0.0)

    def sweep_mean_square_unit_C(self, speeds_mph, band_hz=SEED_BAND_HZ, coherence=0.0,
                                 input_filter=None, band_ratio=2.0):
        """Band mean squares for C = 1 ft at any number of speeds, on shared grids.

        Grid choice: the speeds are sorted and split into bands [V₀, band_ratio·V₀);
        each band uses :func:`default_grid` of its slowest speed V₀ (fine enough for
        V₀'s lag period, so every speed of the band gets 16 to 16·band_ratio points
        per lag period and the same 400 log points per decade) and one evaluation of
        H on it (:meth:`mean_square_unit_C`). A speed alone in its band (and any
        single speed) gets exactly its own default grid, as in :func:`predict_psd`.
        Without tire lag (trailer) the default grid does not depend on speed: one band.
        Results equal one-speed-at-a-time values within the grid convergence
        (tested ≤ 0.1 % for 1–30 mph).

        Parameters
        ----------
        speeds_mph : array_like
            Speeds (mph), > 0.
        band_hz : (float, float)
            Integration band (Hz).
        coherence, input_filter
            See :func:`predict_psd`.
        band_ratio : float
            Ratio of the fastest to the slowest speed of one grid band, > 1.

        Returns
        -------
        ndarray, shape (ns, nout)
            ∫ PSD df (output unit²) per ft of C, in the order of ``speeds_mph`` (flattened).
        """
        lo_hi = _check_band(band_hz)
        sp = np.atleast_1d(np.asarray(speeds_mph, dtype=float)).ravel()
        if sp.size == 0 or not np.all(np.isfinite(sp)) or np.any(sp <= 0):
            raise ArgumentError(f"speeds_mph: expected speeds > 0 mph, got {fmt(speeds_mph)}")
        if not (np.isfinite(band_ratio) and band_ratio > 1):
            raise ArgumentError(f"band_ratio: expected a number > 1, got {fmt(band_ratio)}")
        uniq, inv = np.unique(sp, return_inverse=True)
        wb = float(np.ptp(self.tire_x_in))
        out = np.empty((uniq.size, len(self.outputs)))
        i = 0
        while i < uniq.size:
            j = uniq.size if wb == 0 else int(np.searchsorted(uniq, uniq[i] * band_ratio, "left"))
            j = max(j, i + 1)
            f = default_grid(uniq[i], lo_hi, wb)
            out[i:j] = self.mean_square_unit_C(f, uniq[i:j], coherence, input_filter)
            i = j
        return out[inv.ravel()]


def _check_many_tracks(coherence, n_tracks):
    """With n > 2 tracks one constant γ joins every pair: the input matrix is positive
    semidefinite only for -1/(n-1) <= γ <= 1 (real γ; complex and callable γ are the caller's)."""
    if n_tracks > 2 and isinstance(coherence, numbers.Real) and not isinstance(coherence, bool) \
            and coherence < -1.0 / (n_tracks - 1):
        raise ArgumentError(f"coherence: with {n_tracks} tracks one coherence joins every pair of tracks and "
                            f"must be >= -1/{n_tracks - 1} = {fmt(-1.0 / (n_tracks - 1))}, got {fmt(coherence)}")


def _filter_gain2(input_filter, omega):
    """|F(Ω)|² of an input filter on an array of wavenumbers (cycles/ft), validated."""
    F = np.broadcast_to(np.asarray(input_filter(omega)), np.shape(omega))
    if not np.all(np.isfinite(F)):
        raise ArgumentError("input_filter: returned non-finite gains")
    return np.abs(F) ** 2


_CACHE: "OrderedDict[tuple, FrequencyModel]" = OrderedDict()
_CACHE_MAX = 64


def _cache_get(key, build):
    fm = _CACHE.get(key)
    if fm is None:
        fm = build()
        _CACHE[key] = fm
        if len(_CACHE) > _CACHE_MAX:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    return fm


def _structure_key(st):
    h = hashlib.sha1()
    for name in ("M", "S", "k_susp", "c_susp", "T", "k_tire", "c_tire", "tire_x_in", "tire_y_in"):
        h.update(np.ascontiguousarray(np.asarray(getattr(st, name), dtype=float)).tobytes())
    for name, (row, unit, scale) in st.outputs.items():
        h.update(name.encode())
        h.update(np.ascontiguousarray(np.asarray(row, dtype=float)).tobytes())
        h.update(f"{unit}|{float(scale)!r}".encode())
    h.update(repr(tuple(st.tires)).encode())
    return ("structure", h.hexdigest())


def frequency_model(vehicle="trailer", params=None, structure=None) -> FrequencyModel:
    """Cached :class:`FrequencyModel` for a vehicle and parameter set, or a structure.

    Parameters
    ----------
    vehicle : str, path or Vehicle
        ``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description file
        (:func:`linveh.vehicles.get_vehicle`; a VehicleStructure is used as ``structure``).
        Ignored when ``structure`` is given.
    params : ParameterSet or dict, optional
        Parameters of the vehicle's structure; a dict gives changes to its default
        parameters (``{"k_tire": 1000.0}``, values in the parameters' units). Default: the
        vehicle's default values (the seed's for the seed's vehicles).
    structure : VehicleStructure, optional
        Use this structure instead of ``vehicle``/``params``.

    Returns
    -------
    FrequencyModel
        Built once per distinct parameter values (cache of 64 entries).
    """
    if structure is None and isinstance(vehicle, models.VehicleStructure):
        if params is not None:
            raise ArgumentError("params: must be None when vehicle is a VehicleStructure")
        structure = vehicle
    if structure is not None:
        if not all(hasattr(structure, a) for a in ("M", "S", "T", "k_susp", "c_susp", "k_tire", "c_tire",
                                                   "tire_x_in", "tire_y_in", "outputs", "tires")):
            raise ArgumentTypeError(f"structure: expected a VehicleStructure (linveh.models.structure), "
                                    f"got {fmt(structure)}")
        return _cache_get(_structure_key(structure), lambda: FrequencyModel(structure))
    veh = get_vehicle(vehicle)
    if params is None:
        return _cache_get((veh.key, None), lambda: FrequencyModel(veh.structure()))
    if not isinstance(params, (dict, models.ParameterSet)):
        raise ArgumentTypeError(f"params: expected a ParameterSet or a dict of changes, got {fmt(params)}")
    params = veh.resolve_params(params)
    key = (veh.key, tuple(params.values().items()))
    return _cache_get(key, lambda: FrequencyModel(veh.structure(params)))


# ----------------------------------------------------------------------------- grid
def _check_band(band_hz, name="band_hz"):
    """(low_hz, high_hz) with FREQ_HZ_LIMITS[0] <= low < high <= FREQ_HZ_LIMITS[1]."""
    if type(band_hz) is tuple and len(band_hz) == 2 and all(type(b) is float for b in band_hz) \
            and FREQ_HZ_LIMITS[0] <= band_hz[0] < band_hz[1] <= FREQ_HZ_LIMITS[1]:
        return band_hz                                                    # fast path (the default band)
    b = positive_array(band_hz, name, "Hz", FREQ_HZ_LIMITS, what="band edges")
    if b.shape != (2,):
        raise ArgumentError(f"{name}: expected (low_hz, high_hz), got {fmt(band_hz)}")
    lo, hi = float(b[0]), float(b[1])
    if hi <= lo:
        raise ArgumentError(f"{name}: expected low_hz < high_hz (an empty band is not allowed), "
                            f"got {fmt(band_hz)}")
    return lo, hi


def default_grid(speed_mph, band_hz=SEED_BAND_HZ, wheelbase_in=0.0,
                 points_per_decade=400, points_per_lag_period=16):
    """Frequency grid for band integration (Hz), log-spaced plus a lag-resolving linear grid.

    Parameters
    ----------
    speed_mph : float
        Speed (mph), > 0.
    band_hz : (float, float)
        Band (Hz); both edges are grid points.
    wheelbase_in : float
        Longest front-to-rear tire spacing (in); 0 for no lag (trailer).
    points_per_decade : int
        Log-grid density.
    points_per_lag_period : int
        Points per period V/wheelbase (Hz) of the lag ripple e^(−j2πf·wheelbase/V).

    Returns
    -------
    ndarray
        Increasing frequencies (Hz).

    Notes
    -----
    The lag ripple has period V/wheelbase (Hz), so the linear part gets finer as the
    speed drops (for the M37 in the seed's band: 801 log points plus about 3200
    linear ones at 1 mph, 110 at 30 mph). A grid built for a speed V₀ also serves
    every faster speed (more points per lag period);
    :meth:`FrequencyModel.sweep_mean_square_unit_C` shares one between speeds in
    [V₀, 2·V₀).
    """
    lo, hi = _check_band(band_hz)
    v_in_s = float(np.asarray(speed_mph)) * 5280.0 / 3600.0 * 12.0
    n_log = max(int(np.ceil(points_per_decade * np.log10(hi / lo))) + 1, 2)
    f = np.geomspace(lo, hi, n_log)
    if wheelbase_in > 0:
        df = v_in_s / wheelbase_in / points_per_lag_period
        n_need = (hi - lo) / df + 1 if df > 0 else np.inf
        if not n_need <= MAX_SAMPLES:
            raise ArgumentError(f"speed, band_hz: the grid at {fmt(float(np.asarray(speed_mph)))} mph over "
                                f"{fmt(lo)}-{fmt(hi)} Hz would need {n_need:.3g} points, more than "
                                f"{MAX_SAMPLES:,}; raise the speed or narrow the band")
        n_lin = int(np.ceil((hi - lo) / df)) + 1
        f = sorted_unique(np.concatenate([f, np.linspace(lo, hi, n_lin)]))
    return f


# ----------------------------------------------------------------------------- results
@dataclass
class PredictedPSD:
    """Predicted output PSDs of a vehicle on a C·Ω⁻² road.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies (Hz).
    psd : dict
        Channel -> one-sided PSD (``units[channel]``: g²/Hz or (rad/s²)²/Hz).
    units : dict
        Channel -> PSD unit.
    rms_units : dict
        Channel -> RMS unit (g or rad/s²).
    vehicle : str
    C_ft : float
        Roughness coefficient (ft).
    speed_mph : float
        Speed (mph).
    coherence : str
        Description of the left/right coherence used.
    """

    f_hz: np.ndarray
    psd: dict
    units: dict
    rms_units: dict
    vehicle: str
    C_ft: float
    speed_mph: float
    coherence: str = "0"
    notes: dict = field(default_factory=dict)

    @property
    def channels(self):
        return tuple(self.psd)

    def rms(self, band_hz=SEED_BAND_HZ):
        """RMS in a band: √(∫ PSD df), trapezoidal rule on the grid.

        Parameters
        ----------
        band_hz : (float, float)
            Band (Hz); must lie inside the grid (the PSD is interpolated linearly
            at band edges that are not grid points).

        Returns
        -------
        dict
            Channel -> RMS (g or rad/s²).
        """
        lo, hi = _check_band(band_hz)
        f = self.f_hz
        if lo < f[0] * (1 - 1e-9) or hi > f[-1] * (1 + 1e-9):
            raise ArgumentError(f"band_hz: {fmt(band_hz)} extends outside the computed grid "
                                f"[{f[0]:.4g}, {f[-1]:.4g}] Hz; pass f_hz covering it")
        inner = (f > lo) & (f < hi)
        fb = np.concatenate([[lo], f[inner], [hi]])
        out = {}
        for ch, p in self.psd.items():
            pb = np.concatenate([[np.interp(lo, f, p)], p[inner], [np.interp(hi, f, p)]])
            out[ch] = float(np.sqrt(np.trapezoid(pb, fb)))
        return out

    def to_frame(self):
        """The PSDs as a table: ``f_hz`` then ``<channel>_<unit>`` (e.g. ``bounce_g2_hz``).

        Returns a pandas DataFrame when pandas is installed, else a numpy structured
        array (:func:`linveh._frame.to_frame`).
        """
        cols = {"f_hz": self.f_hz}
        for ch, p in self.psd.items():
            cols[f"{ch}_{_unit_suffix(self.units[ch])}"] = p
        return to_frame(cols)

    def weighted_rms(self, channel="bounce", weighting="Wk", band_hz=None):
        """ISO 2631-1 frequency-weighted RMS of an acceleration channel in g (m/s²).

        Parameters
        ----------
        channel : str
            A channel in g (``bounce``, ``wheel``).
        weighting : str
            ISO 2631-1 weighting (:data:`linveh.comfort.WEIGHTINGS`), default Wk (vertical).
        band_hz : (float, float), optional
            Integration band (Hz); default the grid.

        Returns
        -------
        float
            a_w in m/s² (see :func:`linveh.comfort.weighted_rms`).
        """
        if channel not in self.psd:
            raise ArgumentError(f"channel: expected one of {sorted(self.psd)}, got {channel!r}")
        if self.rms_units.get(channel) != "g":
            raise ArgumentError(f"channel: {channel!r} is in {self.rms_units.get(channel)}, not a linear "
                                "acceleration in g")
        return weighted_rms(self.f_hz, self.psd[channel], weighting, band_hz)

    def plot(self, channels=None, ax=None, label=None, **kw):
        """Log-log plot of the PSDs, one panel per channel (or on ``ax`` for one channel).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from matplotlib.figure import Figure
        chans = list(channels or self.channels)
        if ax is not None:
            if len(chans) != 1:
                raise ArgumentError("channels: give exactly one channel when ax is passed")
            axes, fig = [ax], ax.figure
        else:
            fig = Figure(figsize=(6.0, 2.4 * len(chans)))
            axes = [fig.add_subplot(len(chans), 1, i + 1) for i in range(len(chans))]
        lab = label or f"{self.vehicle}, C={self.C_ft:g} ft, {self.speed_mph:g} mph"
        for a, ch in zip(axes, chans):
            a.loglog(self.f_hz, self.psd[ch], label=lab, **kw)
            a.set_ylabel(f"{ch} PSD ({self.units[ch]})")
            a.set_xlabel("frequency (Hz)")
            a.grid(True, which="both", alpha=0.3)
            a.legend(fontsize=7)
        if ax is None:
            fig.tight_layout()
        return fig


# ----------------------------------------------------------------------------- API
def _check_finite(values, names):
    """No silent NaN: a prediction that is not finite is refused, naming the arguments behind it."""
    if not np.all(np.isfinite(values)):
        raise ArgumentError(f"{names}: the prediction is not finite (overflow or NaN; parameter values "
                            "or input filter gains out of range)")


def _coherence_label(coherence):
    if isinstance(coherence, numbers.Number) and not isinstance(coherence, bool):
        return f"{coherence:g}"
    if callable(coherence):
        return getattr(coherence, "__name__", "callable")
    return type(coherence).__name__


def _psd_unit_C(fm, speed_mph, f, coherence, input_filter):
    """Output PSDs (nf, nout) for C = 1 ft."""
    return fm.psd_unit_C(f, speed_mph, coherence, input_filter)


def _road_input(C, coherence, input_filter):
    """Resolve ``C`` = a roughness (ft) or measured profile(s) to (C_ft, coherence, input_filter).

    A Profile, a (left, right) pair or a {"left", "right"} dict: the spectrum of the linearly
    interpolated trace(s) (:class:`linveh.terrain.input_spectrum.ProfileSpectrum`) as the gain F on
    C·Ω⁻² with the traces' C, and, for a pair, their measured coherency (one trace: the same profile
    on every track, γ = 1); ``coherence`` must then be left at its default.
    """
    from .terrain.input_spectrum import cached_profile_spectrum, is_profile_input
    if not is_profile_input(C):
        return roughness_C(C, "C"), coherence, input_filter
    if not (isinstance(coherence, numbers.Number) and coherence == 0.0):
        raise ArgumentError("coherence: measured profiles carry their own left/right coherency; leave "
                            f"coherence at its default with a profile input, got {coherence!r}")
    sp = cached_profile_spectrum(C)
    F = sp.input_filter()
    if input_filter is not None:
        if not callable(input_filter):
            raise ArgumentError(f"input_filter: expected a callable of wavenumber (cycles/ft), got {input_filter!r}")
        user = input_filter

        def F(omega, _a=F, _b=user):
            return _a(omega) * np.asarray(_b(omega))
    coh = 1.0 if sp.n_tracks == 1 else sp.coherency
    return sp.C_ft, coh, F


def predict_psd(C, speed, vehicle="trailer", f_hz=None, coherence=0.0, params=None,
                structure=None, input_filter=None, band_hz=SEED_BAND_HZ) -> PredictedPSD:
    """Output PSDs of a vehicle on a road of roughness C at a speed (the seed's Figures D-3 to D-11).

    Parameters
    ----------
    C : float, Profile or (Profile, Profile)
        Roughness coefficient (ft) of P(Ω) = C·Ω⁻², 1e-9 to 1 ft (seed: .000232 soft, .000014 hard);
        or a measured trace (every track) or a (left, right) pair / ``{"left", "right"}``
        dict of traces: their measured spectrum as linearly interpolated between the
        samples, and for a pair their coherency
        (:class:`linveh.terrain.input_spectrum.ProfileSpectrum`; ``coherence`` stays at
        its default then).
    speed : float
        Speed (mph), 0.1 to 200 mph (``linveh._validate.SPEED_MPH_LIMITS``; not a bool).
    vehicle : str, path or Vehicle
        ``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description file
        (:func:`linveh.vehicles.get_vehicle`); ignored when ``structure`` is given.
    f_hz : array_like, optional
        Frequencies (Hz), strictly increasing, 1e-3 to 1e4 Hz, at most 2,000,000 of them.
        Default :func:`default_grid` over ``band_hz``.
    coherence : float, callable or cross-spectrum result
        Coherency γ between the tracks: 0 (the seed's assumption), a constant in
        [−1, 1], a callable of wavenumber Ω (cycles/ft), or a result of
        :func:`linveh.terrain.cross_spectrum`; with more than two tracks it applies to
        every pair of tracks (γ from the left one of the pair to the right one).
        Irrelevant for one-track vehicles (the command line refuses it there).
    params : ParameterSet or dict, optional
        Model parameters (see :func:`frequency_model`).
    structure : VehicleStructure, optional
        Use this structure instead of ``vehicle``/``params``.
    input_filter : callable, optional
        Gain F(Ω) (Ω in cycles/ft) applied to every tire's elevation (e.g. tire
        envelopment); the PSDs scale by |F|².
    band_hz : (float, float)
        Band of the default grid (Hz), within 1e-3 to 1e4 Hz.

    Returns
    -------
    PredictedPSD
        PSDs in g²/Hz and (rad/s²)²/Hz; ``.rms(band_hz)``, ``.plot()``.
    """
    C_ft, coherence, input_filter = _road_input(C, coherence, input_filter)
    speed_mph = _check_speed(speed, "speed")
    coherence_function(coherence)                  # validate early, naming the argument
    fm = frequency_model(vehicle, params, structure)
    if f_hz is None:
        f = default_grid(speed_mph, band_hz, float(np.ptp(fm.tire_x_in)))
    else:
        f = positive_array(f_hz, "f_hz", "Hz", FREQ_HZ_LIMITS, what="frequencies").ravel()
        if np.any(np.diff(f) <= 0):
            raise ArgumentError("f_hz: expected strictly increasing frequencies")
    with np.errstate(over="ignore", invalid="ignore"):
        P = C_ft * _psd_unit_C(fm, speed_mph, f, coherence, input_filter)
    _check_finite(P, "params, structure or input_filter")
    psd = {ch: P[:, i] for i, ch in enumerate(fm.outputs)}
    units = {ch: _PSD_UNIT.get(u, f"({u})^2/Hz") for ch, u in fm.units.items()}
    named = structure if structure is not None else vehicle if hasattr(vehicle, "dofs") else fm.structure
    name = getattr(named, "vehicle", "custom")
    return PredictedPSD(f_hz=f, psd=psd, units=units, rms_units=dict(fm.units), vehicle=name,
                        C_ft=C_ft, speed_mph=speed_mph, coherence=_coherence_label(coherence))


def predict_rms(C, speed, vehicle="trailer", coherence=0.0, band_hz=SEED_BAND_HZ, params=None,
                structure=None, input_filter=None):
    """RMS accelerations in a band (the seed's Table D-5 / "Linear Model" rows of Table 4).

    Parameters
    ----------
    C : float, array_like, Profile or (Profile, Profile)
        Roughness coefficient (ft), 1e-9 to 1 ft; or measured trace(s) (see :func:`predict_psd`).
    speed : float or array_like
        Speed (mph), 0.1 to 200 mph; broadcast against ``C`` (at most 2,000,000 values).
    vehicle : str, path or Vehicle
        ``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description file.
    coherence : float, callable or cross-spectrum result
        Coherency between the tracks (see :func:`predict_psd`).
    band_hz : (float, float)
        Integration band (Hz), default the seed's 0.318–31.8 Hz (2–200 rad/s); within 1e-3 to 1e4 Hz.
    params : ParameterSet or dict, optional
    structure : VehicleStructure, optional
    input_filter : callable, optional
        Gain F(Ω) on every tire's elevation (see :func:`predict_psd`).

    Returns
    -------
    dict
        Channel (the vehicle's channels, e.g. bounce, pitch, wheel | bounce, pitch, roll) -> RMS
        in its unit (g, rad/s² or in/s²);
        floats for scalar inputs, arrays of the broadcast shape otherwise.

    Raises
    ------
    linveh._validate.ArgumentError
        (a ValueError; ``ArgumentTypeError`` is also a TypeError) naming the argument:
        C, speed or band_hz outside its limits, non-finite, a bool or a string; bad
        params (unknown names, masses/stiffnesses not > 0, see
        :func:`linveh.models.check_params`); a prediction that would not be finite.

    Notes
    -----
    Grid: a single speed is integrated on its own :func:`default_grid` (the grid of
    :func:`predict_psd`, so ``predict_psd(...).rms()`` is the same number). Arrays of
    speeds are vectorized (:meth:`FrequencyModel.sweep_mean_square_unit_C`): speeds
    within a factor 2 of a band's slowest speed share that speed's default grid,
    which resolves their lag ripple at least as finely as their own grids; the
    results equal one-speed calls within the grid convergence (≤ 1e-4 measured,
    0.1 % tested). Arrays of C only scale the mean squares.
    """
    lo_hi = _check_band(band_hz)
    from .terrain.input_spectrum import is_profile_input
    if is_profile_input(C):
        C, coherence, input_filter = _road_input(C, coherence, input_filter)
    arrays = {"C": positive_array(C, "C", "ft", C_FT_LIMITS, what="roughness coefficients"),
              "speed": positive_array(speed, "speed", "mph", SPEED_MPH_LIMITS, what="speeds")}
    coherence_function(coherence)
    try:
        Cb, Vb = np.broadcast_arrays(arrays["C"], arrays["speed"])
    except ValueError:
        raise ArgumentError(f"C and speed: shapes {arrays['C'].shape} and {arrays['speed'].shape} "
                            "do not broadcast together") from None
    if Cb.size > MAX_SAMPLES:
        raise ArgumentError(f"C and speed: {Cb.size} broadcast values, more than {MAX_SAMPLES:,}")
    fm = frequency_model(vehicle, params, structure)
    # Speed bands sharing a grid and one evaluation of H (a single speed gets its own
    # default grid, identical to predict_psd's); C only scales.
    with np.errstate(over="ignore", invalid="ignore"):
        ms = fm.sweep_mean_square_unit_C(Vb.ravel(), lo_hi, coherence, input_filter)
        rms = np.sqrt(ms * Cb.ravel()[:, None])                  # (N, nout)
    _check_finite(rms, "params, structure or input_filter")
    scalar = Cb.ndim == 0
    return RmsPrediction({ch: (float(rms[0, i]) if scalar else rms[:, i].reshape(Cb.shape))
                          for i, ch in enumerate(fm.outputs)}, C_ft=Cb, speed_mph=Vb, units=dict(fm.units))


def _unit_suffix(unit):
    """'g' -> 'g', 'rad/s^2' -> 'rad_s2', 'g^2/Hz' -> 'g2_hz', '(rad/s^2)^2/Hz' -> 'rad2_s4_hz'."""
    return {"g": "g", "rad/s^2": "rad_s2", "rad/s²": "rad_s2", "in/s^2": "in_s2", "g^2/Hz": "g2_hz",
            "(rad/s^2)^2/Hz": "rad2_s4_hz", "(in/s^2)^2/Hz": "in2_s4_hz"}.get(unit, "".join(c if c.isalnum() else "_" for c in unit))


class RmsPrediction(dict):
    """:func:`predict_rms`'s result: a dict channel -> RMS (g, rad/s²) that also tabulates itself.

    Attributes
    ----------
    C_ft, speed_mph : ndarray
        The broadcast inputs (ft, mph).
    units : dict
        Channel -> RMS unit.
    """

    def __init__(self, values, C_ft, speed_mph, units):
        super().__init__(values)
        self.C_ft, self.speed_mph, self.units = np.asarray(C_ft), np.asarray(speed_mph), units

    def to_frame(self):
        """One row per (C, speed): ``C_ft, speed_mph, <channel>_<unit>`` (e.g. ``bounce_g``).

        A pandas DataFrame when pandas is installed, else a numpy structured array.
        """
        cols = {"C_ft": self.C_ft.ravel(), "speed_mph": self.speed_mph.ravel()}
        for ch, v in self.items():
            cols[f"{ch}_rms_{_unit_suffix(self.units[ch])}"] = np.ravel(v)
        return to_frame(cols)
