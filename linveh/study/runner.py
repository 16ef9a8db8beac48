"""``run_study``: run every case of a study serially, on local worker processes, or on a Dask cluster.

Where it runs (``client``):

* ``"serial"``: in this process, one case after the other.
* ``None`` (default): on this machine's cores, with a ``dask.distributed.LocalCluster``
  of one single-threaded worker process per core (at most one per task) that
  ``run_study`` starts and closes. No server to start. Without ``dask[distributed]``
  installed the study runs serially, with a note saying so (``pip install
  "linveh[dist]"``). A study of a single task also runs serially (starting worker
  processes would cost more than it saves).
* a ``dask.distributed.Client``: the same study on that cluster, unchanged (the
  client is left open); a scheduler address (``"tcp://host:8786"``): a client is
  connected for the study and closed after it. linveh must be installed on the workers.

The study is cut into tasks of ``batch_size`` cases (default: 1 case per task when a
case simulates, shakes or diagnoses; up to 25 for linear predictions, keeping at least
4 tasks per worker). At most a few tasks per worker thread are in flight; as each
finishes (``distributed.as_completed``) its rows are written to the results file and
the next task is submitted, so memory holds only in-flight cases. Seeds come from the
cases (:mod:`linveh.study.sampling`), so any placement gives the same numbers.

Identical numbers. Dask's worker processes run BLAS on one thread; ``run_batch`` does the
same in every mode when ``threadpoolctl`` is installed (it is in the ``dist`` extra), since a
multi-threaded BLAS changes the last bits of some results (≈ 1e-16 relative).

Faults. An output that raises is recorded in its case's row (error type and message)
and the other outputs and cases go on. A worker lost mid-study has its tasks re-run by
the Dask scheduler on the other workers (up to dask's ``distributed.scheduler.
allowed-failures`` times); a task that still fails is recorded as errors of its cases.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import math
import os
import sys
import time
import warnings

from .outputs import compute_case
from .results import ResultWriter, StudyResult, columns
from .sampling import cases as enumerate_cases
from .spec import load_spec

__all__ = ["TextProgress", "close_all", "dask_available", "execute", "resolve_client", "run_batch",
           "run_study", "single_thread_blas", "where_label"]

_CHEAP = {"predict_rms", "predict_psd"}
_NO_DASK_NOTE = ("dask.distributed is not installed: the study ran serially in this process "
                 "(pip install \"linveh[dist]\" for local worker processes and clusters)")


def dask_available():
    """True if ``dask.distributed`` can be imported."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def single_thread_blas():
    """A context in which BLAS runs on one thread (``threadpoolctl``; a no-op without it).

    Multi-threaded BLAS sums in another order than single-threaded BLAS and changes the last
    bits of a result (about 1e-16 relative); Dask's worker processes run single-threaded
    (``OMP_NUM_THREADS=1``), so the serial path does the same to give identical numbers.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


def run_batch(spec, batch):
    """Compute a batch of cases (the task run by a worker), BLAS on one thread.

    Parameters
    ----------
    spec : StudySpec
    batch : list of Case

    Returns
    -------
    list of (Case, list of dict)
        Each case with its rows (statistics only).
    """
    with single_thread_blas():
        return [(c, compute_case(spec, c)) for c in batch]


def _full_rows(case, rows):
    n = len(rows)
    return [{"case": case.index, "case_key": case.key, "seed": case.seed, **case.values, **r, "case_rows": n}
            for r in rows]


def _error_rows(spec, case, err):
    msg = " ".join(str(err).split())[:400]
    return [{"output": o.kind, "quantity": "", "channel": "", "value": math.nan, "unit": "",
             "error": f"{type(err).__name__}: {msg}", "time_s": 0.0} for o in spec.outputs]


def _batch_size(spec, n_cases, n_slots, batch_size):
    if batch_size is not None:
        return max(1, int(batch_size))
    if spec.batch_size is not None:
        return spec.batch_size
    if not set(spec.output_kinds) <= _CHEAP:
        return 1
    return max(1, min(25, n_cases // max(1, 4 * n_slots)))


class TextProgress:
    """A one-line progress bar on a stream (default stderr): items done, rate, time left.

    Call it as ``progress(done, total, elapsed_s)``; the line is redrawn at most every
    ``interval_s`` seconds and when the study completes. ``unit`` names the items
    (``"cases"``, ``"sets"``).
    """

    def __init__(self, stream=None, width=28, interval_s=0.5, unit="cases"):
        self.stream = stream if stream is not None else sys.stderr
        self.width, self.interval_s, self.unit = width, interval_s, unit
        self._last = -math.inf

    def __call__(self, done, total, elapsed_s):
        now = time.monotonic()
        if done < total and now - self._last < self.interval_s:
            return
        self._last = now
        frac = done / total if total else 1.0
        fill = int(round(frac * self.width))
        rate = done / elapsed_s if elapsed_s > 0 else 0.0
        left = (total - done) / rate if rate > 0 else math.inf
        eta = "--:--" if not math.isfinite(left) else time.strftime("%H:%M:%S" if left >= 3600 else "%M:%S",
                                                                       time.gmtime(left))
        self.stream.write(f"\r[{'#' * fill}{'.' * (self.width - fill)}] {done}/{total} {self.unit}, "
                          f"{rate:.2f} {self.unit}/s, {eta} left ")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


class _Sink:
    """Where finished cases go: the results file and/or memory; counts failures."""

    def __init__(self, writer, keep):
        self.writer, self.rows, self.failed, self.run = writer, ([] if keep else None), 0, 0

    def add(self, case, rows):
        full = _full_rows(case, rows)
        if self.writer is not None:
            self.writer.write_case(full)
        if self.rows is not None:
            self.rows.extend(full)
        self.run += 1
        self.failed += any(r["error"] for r in rows)

    def add_batch(self, done):
        for case, rows in done:
            self.add(case, rows)


def resolve_client(client, n_workers, n_tasks, notes):
    """Where to run: ``(mode, client, closers)`` with mode ``"serial"`` or ``"dask"``.

    ``closers`` are the calls that close what was opened here (a local cluster and its
    client, or a client connected to an address); a note is appended to ``notes`` when
    dask is missing and the default local cluster falls back to serial.
    """
    if isinstance(client, str) and client == "serial":
        return "serial", None, []
    if client is None:
        if n_tasks <= 1:
            return "serial", None, []
        if not dask_available():
            warnings.warn(_NO_DASK_NOTE, RuntimeWarning, stacklevel=3)
            notes.append(_NO_DASK_NOTE)
            return "serial", None, []
        from distributed import Client, LocalCluster
        n = n_workers or min(os.cpu_count() or 1, n_tasks)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=logging.ERROR)
        try:
            cl = Client(cluster)
        except BaseException:
            cluster.close()
            raise
        return "dask", cl, [cl.close, cluster.close]
    if isinstance(client, str):
        if not dask_available():
            raise ValueError(f"client: a scheduler address ({client!r}) needs dask.distributed: "
                             "pip install \"linveh[dist]\"")
        from distributed import Client
        try:
            cl = Client(client, timeout="20s")
        except OSError as e:
            raise ValueError(f"client: cannot reach the Dask scheduler at {client!r} ({e})") from None
        return "dask", cl, [cl.close]
    if callable(getattr(client, "submit", None)) and hasattr(client, "scheduler_info"):
        return "dask", client, []
    if hasattr(client, "scheduler_address"):          # a dask cluster object (LocalCluster, ...)
        from distributed import Client
        cl = Client(client)
        return "dask", cl, [cl.close]
    raise ValueError(f"client: expected None (local worker processes), 'serial', a dask.distributed.Client, "
                     f"a dask cluster or a scheduler address, got {type(client).__name__}")


def close_all(closers):
    """Call every closer of :func:`resolve_client`; a failure to close does not hide the run's own error."""
    for close in closers:
        try:
            close()
        except Exception:                            # noqa: BLE001 - best effort at shutdown
            pass


def where_label(client, cl):
    """Text naming where a run went: the local cluster (``client`` None) or the scheduler address."""
    if cl is None:
        return "serial"
    if client is None:
        return f"local cluster, {_n_slots(cl)} worker processes"
    return f"dask scheduler {cl.scheduler_info().get('address', '?')}"


def _n_slots(client):
    try:
        info = client.scheduler_info()
        return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
    except Exception:
        return 1


def execute(fn, batches, client, on_done, on_error, tick, *args):
    """Run ``fn(*args, batch)`` for every batch on a Dask client, a few tasks per worker thread in flight.

    Parameters
    ----------
    fn : callable
        A module-level function (pickled by reference to the workers).
    batches : iterable of list
    client : dask.distributed.Client
    on_done : callable
        ``on_done(result)`` for each finished task, in completion order.
    on_error : callable
        ``on_error(batch, exception)`` for a task that failed (e.g. ``KilledWorker`` after
        repeated worker losses); its result goes to ``on_done``.
    tick : callable
        Called after each task.
    *args
        Leading arguments of ``fn``.
    """
    from distributed import as_completed
    window = max(4, 3 * _n_slots(client))
    it = iter(batches)
    pending = {}

    def submit(batch):
        fut = client.submit(fn, *args, batch, pure=False)
        pending[fut.key] = batch
        return fut

    ac = as_completed([submit(b) for b in itertools.islice(it, window)])
    for fut in ac:
        batch = pending.pop(fut.key)
        try:
            done = fut.result()
        except Exception as e:
            done = on_error(batch, e)
        fut.release()
        on_done(done)
        tick()
        nxt = next(it, None)
        if nxt is not None:
            ac.add(submit(nxt))


def run_study(spec, client=None, out=None, resume=True, progress=None, n_workers=None, batch_size=None):
    """Run a study and return its tidy table.

    Parameters
    ----------
    spec : StudySpec, dict or path
        The study (:mod:`linveh.study.spec`: what varies and what to compute).
    client : None, "serial", dask.distributed.Client or str
        Where to run (see the module docstring): None = local worker processes
        (serial, with a note, without dask), ``"serial"`` = this process, a Client or
        a scheduler address = that Dask cluster.
    out : path, optional
        Results file (``.csv``, or ``.parquet`` with pyarrow), written as cases finish.
        Without it, the rows are kept in memory.
    resume : bool
        With ``out``: keep the complete cases already in the file and run only the
        others (default). False starts the file afresh (overwriting it).
    progress : callable or bool, optional
        ``progress(done_cases, total_cases, elapsed_s)`` after each task; True: a
        :class:`TextProgress` bar on stderr.
    n_workers : int, optional
        Worker processes of the default local cluster (default: cores, at most tasks).
    batch_size : int, optional
        Cases per task (default: see the module docstring, or the spec's ``batch_size``).

    Returns
    -------
    StudyResult
        ``.to_frame()`` (pandas), ``.rows()``, ``.errors()``, ``.summary()``.

    Raises
    ------
    linveh.study.SpecError
        If the description is invalid (naming the key).
    ValueError
        Bad ``client`` or ``out`` (or a results file from another study).
    """
    t0 = time.perf_counter()
    spec = load_spec(spec)
    all_cases = enumerate_cases(spec)
    cols = columns(spec.variables)
    notes = []
    writer = None
    if out is not None:
        writer = ResultWriter(out, cols, {c.key: c.seed for c in all_cases}, resume=resume)
    todo = [c for c in all_cases if writer is None or c.key not in writer.done]
    if progress is True:
        progress = TextProgress()
    sink = _Sink(writer, keep=out is None)
    total, n_before = len(all_cases), len(all_cases) - len(todo)
    closers = []
    complete = False
    try:
        mode, cl, closers = resolve_client(client, n_workers, len(todo), notes)
        slots = _n_slots(cl) if mode == "dask" else 1
        bs = _batch_size(spec, len(todo), slots, batch_size)
        batches = [todo[i:i + bs] for i in range(0, len(todo), bs)]

        def tick():
            if progress:
                progress(n_before + sink.run, total, time.perf_counter() - t0)

        tick()
        where = where_label(client, cl)
        if mode == "serial":
            for b in batches:
                sink.add_batch(run_batch(spec, b))
                tick()
        else:
            execute(run_batch, batches, cl, sink.add_batch,
                    lambda b, e: [(c, _error_rows(spec, c, e)) for c in b], tick, spec)
        complete = True
    finally:
        close_all(closers)
        if writer is not None:
            writer.close(complete=complete)
    if n_before:
        notes.append(f"resumed {n_before} finished cases from {out}")
    res = StudyResult(spec, cols, path=out, rows=sink.rows, n_cases=total, n_run=sink.run, n_failed=sink.failed,
                      elapsed_s=time.perf_counter() - t0, where=where, notes=notes)
    if n_before:                                     # failures among the resumed cases count too
        res.n_failed = len({r["case"] for r in res.errors()})
    return res
