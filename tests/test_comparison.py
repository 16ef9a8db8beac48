"""compare(): zero error against itself, 3 dB for a doubled PSD, run weighting, worst places, map."""

import math

import numpy as np
import pytest

from linveh.workbench.comparison import band_powers, compare, ride_segment_length
from linveh.workbench import VehicleModel
from linveh.io import MeasurementSet, PsdData, RideData, RmsData, Run, Surface
from linveh.shake.result import ShakeResult

HARD = Surface("hard", C_ft=1.4e-5)
F_PSD = np.linspace(0.0, 40.0, 2001)


def _shake_rows():
    f = np.array([0.8, 1.5, 2.0, 3.0, 6.0, 9.0, 12.0])
    n = f.size
    lev = ["0.1in"] * n * 3 + ["0.5in"] * n * 3
    ch = (["bounce"] * n + ["pitch"] * n + ["wheel"] * n) * 2
    ff = np.tile(f, 6)
    disp = np.where(np.array(lev) == "0.1in", 0.1, 0.5)
    return ShakeResult(np.array(lev, object), np.array(["tire"] * ff.size, object), ff, disp,
                       np.array(ch, object), np.ones(ff.size), np.full(ff.size, np.nan))


def _self_set(model, psd_scale=1.0, bump=None):
    """A set whose data are the model's own predictions (times psd_scale, optionally one bumped band)."""
    runs = []
    for v in (3.0, 6.0):
        p = model.predict_psd(HARD, v, F_PSD[1:])
        chans = {c: np.concatenate([[0.0], psd_scale * np.asarray(x)]) for c, x in p.items()}
        if bump is not None and bump[0] == v:
            _, ch, lo, hi, factor = bump
            m = (F_PSD >= lo) & (F_PSD <= hi)
            chans[ch] = chans[ch] * np.where(m, factor, 1.0)
        runs.append(Run(f"hard-{v:g}-psd", "psd", "hard", v, PsdData(F_PSD.copy(), chans)))
    rows = []
    for v in (3.0, 6.0):
        for c, x in model.predict_rms(HARD, v).items():
            rows.append(("hard", v, c, math.sqrt(psd_scale) * x))
    runs.append(Run("field", "rms", None, None, RmsData(rows)))
    sh = _shake_rows()
    sh.gain = math.sqrt(psd_scale) * model.shake_gains(sh)
    runs.append(Run("lab", "shake", None, None, sh))
    return MeasurementSet("trailer", None, {"hard": HARD}, runs)


def test_model_against_itself_is_zero():
    m = VehicleModel("trailer")
    c = compare(_self_set(m), m)
    assert c.overall < 1e-6
    assert np.max(np.abs(c.errors_db())) < 1e-6
    for ch in c.channels:
        assert ch["lsd_db"] < 1e-9 and ch["rms_ratio"] == pytest.approx(1.0, abs=1e-9)
    assert {x["kind"] for x in c.cells} == {"psd", "rms", "shake"}
    assert c.skipped == []


def test_doubled_psd_is_3_db_everywhere():
    m = VehicleModel("trailer")
    c = compare(_self_set(m, psd_scale=2.0), m)
    e = c.errors_db()
    np.testing.assert_allclose(e, 10 * math.log10(2.0), atol=1e-6)
    assert c.overall == pytest.approx(10 * math.log10(2.0), abs=1e-6)
    for ch in c.channels:
        assert ch["rms_ratio"] == pytest.approx(math.sqrt(2.0), rel=1e-9)


def test_overall_weights_runs_equally_and_matches_residuals():
    m = VehicleModel("trailer")
    ms = _self_set(m)
    # the rms run (6 rows) 3 dB off, everything else exact
    ms.runs[2].data.rows = [(s, v, ch, x * 10 ** (3 / 20)) for s, v, ch, x in ms.runs[2].data.rows]
    c = compare(ms, m)
    n_runs = 4
    assert c.overall == pytest.approx(math.sqrt(9.0 / n_runs), rel=1e-6)
    assert c.overall == pytest.approx(float(np.sqrt(np.mean(c.residuals() ** 2))), rel=1e-12)
    assert c.run_rms_db["field"] == pytest.approx(3.0, abs=1e-6)


def test_worst_names_run_channel_band():
    m = VehicleModel("trailer")
    # +6 dB (×4 power) on the wheel PSD of the 6 mph run, inside the 10 Hz band (8.91–11.2 Hz)
    c = compare(_self_set(m, bump=(6.0, "wheel", 8.0, 12.5, 4.0)), m)
    (w,) = c.worst(1)
    assert w.startswith("trailer wheel, hard-6-psd: predicted 6.0 dB too low in the 8.91–11.2 Hz band"), w
    cell = max(c.cells, key=lambda x: abs(x["error_db"]))
    assert (cell["run"], cell["channel"], round(cell["band_hz"], 3)) == ("hard-6-psd", "wheel", 10.0)
    c2 = compare(_self_set(m, bump=(3.0, "bounce", 1.0, 5.0, 0.25)), m)
    assert "trailer bounce, hard-3-psd: predicted 6.0 dB too high" in c2.worst(1)[0]


def test_error_map_table_and_plot():
    m = VehicleModel("trailer")
    c = compare(_self_set(m, psd_scale=2.0), m)
    t = c.error_map()
    assert len(t.rows) == len(c.cells)
    assert t.columns[:3] == ["run", "kind", "channel"] and "error_db" in t.columns
    fig = c.plot_map()
    ax = fig.axes[0]
    assert "Hz" in ax.get_xlabel()
    assert any("dB" in a.get_ylabel() for a in fig.axes[1:])
    assert len(ax.get_yticklabels()) == len({c._label(x) for x in c.cells})


def _spectral_series(f_pred, psd_fn, duration_s, fs, rng):
    """A series whose FFT amplitudes follow a PSD exactly (random phases)."""
    n = int(duration_s * fs)
    f = np.fft.rfftfreq(n, 1 / fs)
    S = np.zeros(f.size)
    S[1:] = psd_fn(f[1:])
    amp = np.sqrt(S * fs * n / 2.0)
    X = amp * np.exp(2j * np.pi * rng.random(f.size))
    X[0] = 0
    return np.fft.irfft(X, n)


def test_ride_run_from_the_model_spectrum_is_near_zero():
    m = VehicleModel("trailer")
    fs, dur = 100.0, 200.0
    rng = np.random.default_rng(3)
    chans = {}
    for ch in ("bounce", "wheel"):
        chans[ch] = _spectral_series(None, lambda f, ch=ch: m.predict_psd(HARD, 3.0, f)[ch], dur, fs, rng)
    n = chans["bounce"].size
    ms = MeasurementSet("trailer", None, {"hard": HARD},
                        [Run("hard-3", "ride", "hard", 3.0, RideData(np.arange(n) / fs, chans))])
    c = compare(ms, m)
    e = c.errors_db()
    fc = np.array([x["band_hz"] for x in c.cells])
    # Welch/Hamming scatter of a 200 s record: ~4.3/sqrt(B·T) dB, B the band width
    assert np.max(np.abs(e)) < 1.5, e
    assert np.max(np.abs(e[fc > 2.0])) < 0.6, e[fc > 2.0]
    assert abs(np.mean(e)) < 0.25 and c.overall < 0.5
    assert ride_segment_length(n) == 8192


def test_band_powers_equals_stats_band_rms():
    from linveh.stats import band_rms, third_octave_bands
    rng = np.random.default_rng(0)
    f = np.sort(rng.uniform(0.1, 50, 500))
    P = rng.uniform(0, 1, (2, f.size))
    b = third_octave_bands(0.318, 31.8)
    got = band_powers(f, P, b[:, [0, 2]])
    for k in range(2):
        want = [band_rms(f, P[k], (lo, hi)) ** 2 for lo, _, hi in b]
        np.testing.assert_allclose(got[k], want, rtol=1e-10)


def test_psd_grid_not_covering_a_band_is_reported():
    m = VehicleModel("trailer")
    f = np.linspace(0.5, 20.0, 400)
    p = m.predict_psd(HARD, 3.0, f)
    ms = MeasurementSet("trailer", None, {"hard": HARD}, [Run("short", "psd", "hard", 3.0, PsdData(f, p))])
    c = compare(ms, m)
    assert c.skipped and all("outside the data grid" in s for s in c.skipped)
    assert c.overall < 1e-6


def test_repeated_compare_is_identical():
    """compare caches each ride run's Welch PSDs: a second call must give the same cells exactly
    (speed is measured in benchmarks/bench_workbench.py, not here)."""
    m = VehicleModel("trailer")
    ms = _self_set(m)
    a, b = compare(ms, m), compare(ms, m)
    assert [c["error_db"] for c in a.cells] == [c["error_db"] for c in b.cells]
    assert a.overall == b.overall


def test_error_map_keeps_each_rms_condition():
    """Each (surface, speed) row of an rms run gets its own map column: none is overwritten."""
    import numpy as np
    from linveh.workbench import VehicleModel
    from linveh.io import seed_measurements
    from linveh.workbench.comparison import compare
    c = compare(seed_measurements("trailer"), VehicleModel("trailer"))
    fig = c.plot_map()
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels == ["RMS soft 3 mph", "RMS hard 3 mph", "RMS hard 6 mph"]
    Z = ax.images[0].get_array()
    n_cells = sum(1 for cell in c.cells if cell["kind"] == "rms")
    assert int(np.ma.count(Z)) == n_cells == 8   # Table C-1 trailer: 9 values, one N/A


def test_residual_vector_equals_comparison_residuals_and_band_matrix():
    """The fitter's fast path gives compare()'s residuals exactly; band_matrix is band_powers' linear map."""
    from linveh.io import seed_measurements
    from linveh.workbench.comparison import band_matrix, band_powers, residual_vector
    m = VehicleModel("trailer").with_effect("tire_envelopment", length_in=6.0)
    for ms in (_self_set(VehicleModel("trailer"), psd_scale=2.0), seed_measurements("trailer")):
        assert np.array_equal(residual_vector(ms, m), compare(ms, m).residuals())
    f = np.linspace(0.1, 40.0, 500)
    P = np.random.default_rng(1).random((3, f.size))
    edges = np.array([[0.355, 0.447], [1.0, 1.26], [28.2, 35.5]])
    assert np.allclose(P @ band_matrix(f, edges).T, band_powers(f, P, edges), rtol=1e-12)


def test_error_map_is_plain_data_and_map_has_caption():
    """The analysis layer returns an ErrorMap (no report import); the map notes its empty cells."""
    from linveh.io import seed_measurements
    from linveh.workbench.comparison import ErrorMap
    c = compare(seed_measurements("trailer"), VehicleModel("trailer"))
    t = c.error_map()
    assert isinstance(t, ErrorMap) and t.column("error_db") == [x["error_db"] for x in c.cells]
    with pytest.raises(ValueError, match="no column"):
        t.column("nope")
    fig = c.plot_map()
    texts = " ".join(x.get_text() for x in fig.texts)
    assert "Grey" in texts and "empty cells" in texts and "Hz" in texts


def test_compare_names_the_run_that_cannot_be_compared():
    """A psd run with one frequency above 0 Hz, built in memory (the loader refuses such a file), gives a named
    ComparisonError naming the run instead of numpy's IndexError (issue 11, found by fuzzing)."""
    from linveh.workbench.comparison import ComparisonError
    ms = MeasurementSet("trailer", None, {"hard": Surface("hard", C_ft=1.4e-5)},
                        [Run("p1", "psd", "hard", 3.0, PsdData(np.array([0.0, 10.0]),
                                                               {"bounce": np.array([1e-4, 1e-4])}))])
    with pytest.raises(ComparisonError, match=r"run 'p1' \(psd, surface 'hard', 3 mph\).*2 frequencies"):
        compare(ms, VehicleModel("trailer"))
