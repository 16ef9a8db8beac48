"""Compiled stepping kernel of the piecewise-affine simulator (numba).

The same algorithm as the numpy loop of :mod:`linveh.nonlinear.core` (``_step_numpy``), on
arrays: per internal step one product with the regime's ``[E; G E]``, the guards' signs, and
on a crossing the linear location of the event rounded to ``dt / 2**K``, the dyadic
propagation, the mode switch with its reset rows and the rest of the step in the new regime.
Regimes (``expm``) are computed in Python: when a run enters a regime the tables do not hold
yet, :func:`step` returns :data:`NEED_REGIME` with the run's state saved mid-step; the driver
(``core._step_compiled``) adds the regime and calls again, and the run resumes where it stopped.

Many runs of one layout (a batch) are stepped in one call, one after the other; each has its own
inputs, state, delayed-memory history and system (an index into the regime tables, so runs of
one vehicle, soil and speed share their regimes).

numba is a heavy optional dependency (install ~210 MB with llvmlite, ~0.5 s to import):
``linveh.nonlinear.core`` imports this module only when a run starts, and steps with its numpy
loop where numba is missing or ``LINVEH_NO_NUMBA=1``. ``cache=True``: the compiled code is kept
beside this file (``__pycache__``) or, where that is read-only, in numba's user cache directory.
"""

import numba
import numpy as np

#: :func:`step` status codes.
DONE, NEED_REGIME, DIVERGED = 0, 1, 2

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _lookup(keys, ids, n_keys, key):
    """Global regime id of ``key`` in the sorted ``keys[:n_keys]``, -1 if absent."""
    lo, hi = 0, n_keys
    while lo < hi:
        mid = (lo + hi) // 2
        if keys[mid] < key:
            lo = mid + 1
        else:
            hi = mid
    if lo < n_keys and keys[lo] == key:
        return ids[lo]
    return -1


@_jit
def _matvec(A, x, out, n_rows):
    """``out[:n_rows] = A[:n_rows] @ x`` (rows of A contiguous)."""
    n = x.shape[0]
    for i in range(n_rows):
        s = 0.0
        for j in range(n):
            s += A[i, j] * x[j]
        out[i] = s


@_jit
def _matvec_t(A_t, x, out, n_out):
    """``out[:n_out] = A_t[:, :n_out].T @ x`` column by column (contiguous rows of the transposed matrix,
    vectorized); each element summed over the columns in order, as the dot product of a row."""
    for i in range(n_out):
        out[i] = 0.0
    for j in range(x.shape[0]):
        xj = x[j]
        for i in range(n_out):
            out[i] += A_t[j, i] * xj


@_jit
def _propagate(pows_t, K, xi, nfrac, tmp):
    """``xi`` propagated in place by ``nfrac * dt / 2**K`` with the dyadic powers ``pows_t[j] = E(dt/2**j).T``.

    Column by column over the transposed powers (contiguous, vectorized); each element is summed over
    the columns in order, as the dot product of a row.
    """
    N = xi.shape[0]
    for j in range(K, -1, -1):
        if nfrac & (1 << (K - j)):
            _matvec_t(pows_t[j], xi, tmp, N)
            for i in range(N):
                xi[i] = tmp[i]


@_jit
def step(b0, K, nsub, n_steps, h, tol, scale_lim, max_ev, nx, nu, io0,
         U, WdT, XI, MODE, REG, KK, PEND, PEND_POS, PEND_NEV, NEXT_FILL, LAST_CHECK, NEV,
         X, RID, VISITED,
         mhist, m_static, ds_each, dsteps, front_idx,
         SYS, radix, stride, keys, key_ids, n_keys,
         EGt, G, NG, TG_EL, TG_MODE, POWS, RS_IDX, RS_ROW):
    """Step runs ``b0 ..`` of a batch to their end (or until one needs a regime, or diverges).

    Per run b (first axis): ``U[b]`` (nu, n_steps+1) inputs, ``WdT[b]`` (n_steps, nu) input rates,
    ``XI[b]`` (N,) state, ``MODE[b]`` (n_el,) modes, ``REG[b]`` its regime, ``KK[b]`` the next
    step, ``PEND*`` a step interrupted for a new regime, ``NEXT_FILL``/``LAST_CHECK`` the
    delayed-memory and divergence bookkeeping, ``NEV`` its events; outputs ``X[b]`` (nx, n_samp),
    ``RID[b]`` (n_samp,), ``VISITED[b]`` (regimes entered). Delayed memory: ``mhist[b]``
    (n_follow, n_steps+1), ``m_static``, ``ds_each`` (delays in steps), ``dsteps`` (their minimum),
    ``front_idx`` (state index of each tire ahead's Y_max). Regimes: key ``SYS[b] * stride +
    sum(MODE * radix)`` in ``keys``/``key_ids``; per regime ``EGt`` ([E; G E] transposed),
    ``G``, ``NG`` guards, their targets ``TG_EL``/``TG_MODE``, ``POWS`` (dyadic powers, transposed);
    reset rows per system, element and mode ``RS_IDX`` (state index or -1), ``RS_ROW``.

    Returns
    -------
    (status, b, k) : :data:`DONE`, or :data:`NEED_REGIME` / :data:`DIVERGED` for run b at step k.
    """
    B = XI.shape[0]
    N = XI.shape[1]
    n_el = MODE.shape[1]
    n_fol = front_idx.shape[0]
    n_rs = RS_IDX.shape[3]
    full = 1 << K
    ws = nx + nu
    y = np.empty(EGt.shape[2])
    cur = np.empty(N)
    end = np.empty(N)
    tmp = np.empty(N)
    g0 = np.empty(G.shape[1])
    g1 = np.empty(G.shape[1])
    rsv = np.empty(n_rs)
    for b in range(b0, B):
        xi = XI[b]
        sysb = SYS[b]
        r = REG[b]
        k = KK[b]
        while k < n_steps:
            in_event = False
            pos = 0
            nev = 0
            if PEND[b]:
                # resume a step interrupted for a new regime: cur (after the reset) is in xi
                code = sysb * stride
                for e in range(n_el):
                    code += MODE[b, e] * radix[e]
                r = _lookup(keys, key_ids, n_keys, code)
                if r < 0:
                    return NEED_REGIME, b, k
                VISITED[b, r] = 1
                PEND[b] = 0
                pos = PEND_POS[b]
                nev = PEND_NEV[b]
                for i in range(N):
                    cur[i] = xi[i]
                if pos >= full:
                    for i in range(N):
                        end[i] = cur[i]
                else:
                    for i in range(N):
                        end[i] = cur[i]
                    _propagate(POWS[r], K, end, full - pos, tmp)
                    in_event = True
            else:
                if n_fol > 0 and k >= NEXT_FILL[b]:
                    # delayed Y_max of the tire ahead for the next block of steps (history >= tau old)
                    blk = max(1, int(dsteps[b]) - 1)
                    jend = min(k + 1 + blk, n_steps + 1)
                    for j in range(k + 1, jend):
                        for f in range(n_fol):
                            jj = j - ds_each[b, f]
                            ja = int(np.floor(jj))
                            fa = jj - ja
                            jac = min(max(ja, 0), k)
                            jb = min(max(ja + 1, 0), k)
                            val = mhist[b, f, jac] * (1 - fa) + mhist[b, f, jb] * fa
                            if jj <= 0:
                                val = m_static[b, f]
                            U[b, io0 + f, j] = val
                        for f in range(n_fol):
                            WdT[b, j - 1, io0 + f] = (U[b, io0 + f, j] - U[b, io0 + f, j - 1]) / h
                    NEXT_FILL[b] = jend - 1
                for i in range(nu):
                    xi[ws + i] = WdT[b, k, i]
                # y = [E; G E] @ xi, column by column (contiguous columns of the transposed table)
                ng = NG[r]
                ny = N + ng
                _matvec_t(EGt[r], xi, y, ny)
                crossed = False
                for i in range(N, ny):
                    if y[i] < -tol:
                        crossed = True
                        break
                if crossed:
                    for i in range(N):
                        cur[i] = xi[i]
                        end[i] = y[i]
                    in_event = True
                else:
                    for i in range(N):
                        xi[i] = y[i]
            if in_event:
                while True:
                    ng = NG[r]
                    _matvec(G[r], cur, g0, ng)
                    _matvec(G[r], end, g1, ng)
                    a = -1
                    best = 0.0
                    for i in range(ng):
                        if g1[i] < -tol:
                            den = g0[i] - g1[i]
                            fr = 0.0
                            if den > 0:
                                fr = max(g0[i], 0.0) / den
                            if a < 0 or fr < best:
                                a = i
                                best = fr
                    if a < 0 or nev >= max_ev:
                        break
                    remaining = full - pos
                    nf = min(max(int(np.rint(best * remaining)), 0), remaining)
                    if nf > 0:
                        _propagate(POWS[r], K, cur, nf, tmp)
                    pos += nf
                    ie = TG_EL[r, a]
                    tgt = TG_MODE[r, a]
                    MODE[b, ie] = tgt
                    # reset rows, evaluated on the state before the reset
                    for m in range(n_rs):
                        idx = RS_IDX[sysb, ie, tgt, m]
                        if idx >= 0:
                            s = 0.0
                            row = RS_ROW[sysb, ie, tgt, m]
                            for j in range(N):
                                s += row[j] * cur[j]
                            rsv[m] = s
                    for m in range(n_rs):
                        idx = RS_IDX[sysb, ie, tgt, m]
                        if idx >= 0:
                            cur[idx] = rsv[m]
                    NEV[b] += 1
                    nev += 1
                    code = sysb * stride
                    for e in range(n_el):
                        code += MODE[b, e] * radix[e]
                    r = _lookup(keys, key_ids, n_keys, code)
                    if r < 0:
                        # a regime the tables do not hold: save the interrupted step and ask for it
                        for i in range(N):
                            xi[i] = cur[i]
                        PEND[b] = 1
                        PEND_POS[b] = pos
                        PEND_NEV[b] = nev
                        KK[b] = k
                        REG[b] = -1
                        return NEED_REGIME, b, k
                    VISITED[b, r] = 1
                    if pos >= full:
                        for i in range(N):
                            end[i] = cur[i]
                        break
                    for i in range(N):
                        end[i] = cur[i]
                    _propagate(POWS[r], K, end, full - pos, tmp)
                for i in range(N):
                    xi[i] = end[i]
            if n_fol > 0:
                for f in range(n_fol):
                    mhist[b, f, k + 1] = xi[front_idx[f]]
            if nsub == 1 or (k + 1) % nsub == 0:
                js = (k + 1) // nsub
                for i in range(nx):
                    X[b, i, js] = xi[i]
                RID[b, js] = r
            if k - LAST_CHECK[b] >= 255 or k == n_steps - 1:
                LAST_CHECK[b] = k
                bad = False
                for i in range(N):
                    if not np.isfinite(xi[i]):
                        bad = True
                for i in range(nx):
                    if abs(xi[i]) > scale_lim:
                        bad = True
                if bad:
                    KK[b] = k
                    REG[b] = r
                    return DIVERGED, b, k
            k += 1
        KK[b] = k
        REG[b] = r
    return DONE, B, 0


@_jit
def rows_on_samples(A, rid, X, Us, Wd, use_w, out):
    """``out[:, s] = A[rid[s]] @ [X[:, s]; Us[:, s]; Wd[:, s]; 1]`` for every sample s (no BLAS).

    ``A`` (n_reg, m, N) rows over xi per regime id, ``rid`` (n_samp,) the regime id of each sample
    (an empty array: ``A[0]`` for all), ``X`` (nx, n_samp), ``Us`` (nu, n_samp), ``Wd`` (nu, n_samp)
    read only when ``use_w``; ``out`` (m, n_samp). Each sample's sum runs over the columns in order
    (X, Us, Wd, then the constant), a zero coefficient skipped (which changes no sum of finite
    numbers); the samples of a stretch in one regime are summed together (contiguous, vectorized).
    """
    nx = X.shape[0]
    nu = Us.shape[0]
    ns = X.shape[1]
    m = A.shape[1]
    one = A.shape[2] - 1
    whole = rid.shape[0] == 0
    s0 = 0
    while s0 < ns:
        r = 0 if whole else rid[s0]
        s1 = ns if whole else s0 + 1
        while s1 < ns and rid[s1] == r:
            s1 += 1
        for i in range(m):
            for s in range(s0, s1):
                out[i, s] = 0.0
            for j in range(nx):
                a = A[r, i, j]
                if a != 0.0:
                    for s in range(s0, s1):
                        out[i, s] += a * X[j, s]
            for j in range(nu):
                a = A[r, i, nx + j]
                if a != 0.0:
                    for s in range(s0, s1):
                        out[i, s] += a * Us[j, s]
            if use_w:
                for j in range(nu):
                    a = A[r, i, nx + nu + j]
                    if a != 0.0:
                        for s in range(s0, s1):
                            out[i, s] += a * Wd[j, s]
            a = A[r, i, one]
            for s in range(s0, s1):
                out[i, s] += a
        s0 = s1


@_jit
def matmul(A, B, out):
    """``out = A @ B`` for a small ``A`` (m, n) and a long ``B`` (n, n_samp), without BLAS threads
    (each element summed over ``n`` in order, zero coefficients skipped)."""
    m, n = A.shape
    ns = B.shape[1]
    for i in range(m):
        for s in range(ns):
            out[i, s] = 0.0
        for j in range(n):
            a = A[i, j]
            if a != 0.0:
                for s in range(ns):
                    out[i, s] += a * B[j, s]
