"""linveh.study: the spec, per-case seeds, outputs, streaming/resume, and runs on a 2-process LocalCluster."""
import builtins
import json
import logging
import os
import sys

import numpy as np
import pandas as pd
import pytest

import linveh
from linveh.study import SpecError, cases, load_spec, run_study
from linveh.study import runner as study_runner
from linveh.study.results import read_rows

SIM_SPEC = {
    "name": "nonlinear", "vehicle": "trailer", "seed": 11, "replicates": 2,
    "vary": {"param.c_susp": [8.0, 24.0], "speed_mph": [5.0, 10.0]},
    "fixed": {"C_ft": 0.000232, "soil": "seed"},
    "outputs": [{"kind": "simulate", "duration_s": 4.0, "discard_s": 1.0}, "predict_rms"],
}
# one case with k_tire = 0 (a singular model: its outputs raise), the others fine
FAULT_SPEC = {
    "name": "fault", "vehicle": "trailer", "seed": 3, "sampling": "list",
    "fixed": {"C_ft": 0.000232},
    "cases": [{"speed_mph": 5.0}, {"speed_mph": 5.0, "param.k_tire": 0.0}, {"speed_mph": 10.0}],
    "outputs": [{"kind": "simulate", "duration_s": 4.0, "discard_s": 1.0}, "predict_rms"],
}
PREDICT_SPEC = {
    "name": "predict", "vehicle": "truck", "seed": 1,
    "vary": {"speed_mph": [5.0, 10.0, 20.0], "param.k_susp_front": [1000.0, 1500.0]},
    "fixed": {"C_ft": 0.000014},
    "outputs": ["predict_rms", {"kind": "predict_psd", "bands_hz": [[0.5, 2.0], [2.0, 10.0]]}],
}


def _frame(res):
    return res.to_frame().drop(columns="time_s")


@pytest.fixture(scope="module")
def serial_sim(tmp_path_factory):
    """The serial reference of SIM_SPEC, streamed to a file (``.path``)."""
    return run_study(SIM_SPEC, client="serial", out=tmp_path_factory.mktemp("serial") / "sim.csv")


# ----------------------------------------------------------------------------- spec
@pytest.mark.parametrize("change, key", [
    ({"vehicle": "bus"}, "vehicle"),
    ({"vary": {"speed_mph": [5.0, -1.0]}}, "vary.speed_mph[1]"),
    ({"vary": {"param.nope": [1.0]}}, "vary.param.nope"),
    ({"vary": {"speed_mph": {"low": 1, "high": 5}}}, "vary.speed_mph"),
    ({"outputs": [{"kind": "simulate", "duration": 4}]}, "outputs[0].duration"),
    ({"outputs": ["fly"]}, "outputs[0].kind"),
    ({"fixed": {"soil": "mud", "C_ft": 0.0001}}, "fixed.soil"),
    ({"fixed": {"profile": "soft:nowhere"}}, "fixed.profile"),
    ({"replicates": 0}, "replicates"),
    ({"colour": "red"}, "colour"),
    ({"fixed": {"soil": "seed"}}, "vary/fixed"),          # no road for the road outputs
])
def test_spec_errors_name_the_key(change, key):
    bad = {**SIM_SPEC, **change}
    with pytest.raises(SpecError) as e:
        load_spec(bad)
    assert e.value.key == key
    assert f"'{key}'" in str(e.value) and "expected" in str(e.value)


def test_spec_file_errors_name_the_file(tmp_path):
    p = tmp_path / "s.json"
    p.write_text(json.dumps({**SIM_SPEC, "seed": -2}))
    with pytest.raises(SpecError, match=r"s\.json: study spec key 'seed': expected an integer >= 0, got -2"):
        load_spec(p)
    p.write_text("{not json")
    with pytest.raises(SpecError, match=r"valid JSON"):
        load_spec(p)


# ----------------------------------------------------------------------------- sampling and seeds
def test_seeds_come_from_the_case_not_the_order():
    cs = cases(SIM_SPEC)
    assert len(cs) == 8
    assert load_spec(load_spec(SIM_SPEC).to_dict()) == load_spec(SIM_SPEC)
    # common random numbers: same replicate -> same road seed; replicates differ
    by_rep = {}
    for c in cs:
        by_rep.setdefault(c.values["replicate"], set()).add(c.seed)
    assert all(len(s) == 1 for s in by_rep.values()) and by_rep[0] != by_rep[1]
    # reordering the grid changes indices, not a case's key or seed
    spec2 = dict(SIM_SPEC, vary={"speed_mph": [10.0, 5.0], "param.c_susp": [24.0, 8.0]})
    seeds = {c.key: c.seed for c in cs}
    other = cases(spec2)
    assert {c.key: c.seed for c in other} == seeds
    assert [c.key for c in other] != [c.key for c in cs]
    # independent roads per case on request; a different study seed gives other seeds
    own = cases(dict(SIM_SPEC, common_random_numbers=False))
    assert len({c.seed for c in own}) == 8
    assert not {c.seed for c in cases(dict(SIM_SPEC, seed=12))} & set(seeds.values())


def test_latin_hypercube_is_stratified_and_seeded():
    spec = {"vehicle": "trailer", "seed": 5, "sampling": "lhs", "n_samples": 20,
            "vary": {"param.c_susp": {"low": 4.0, "high": 40.0, "scale": "log"},
                     "speed_mph": {"low": 2.0, "high": 22.0}, "C_ft": [0.000014, 0.000232]},
            "outputs": ["predict_rms"]}
    cs = cases(spec)
    assert len(cs) == 40
    v = np.array([c.values["speed_mph"] for c in cs[:20]])
    assert np.array_equal(np.sort(np.floor((v - 2.0) / 1.0)), np.arange(20))   # one point per stratum
    u = np.log(np.array([c.values["param.c_susp"] for c in cs[:20]]) / 4.0) / np.log(10.0)
    assert np.array_equal(np.sort(np.floor(u * 20)), np.arange(20))
    assert [c.values for c in cases(spec)] == [c.values for c in cs]
    assert [c.values for c in cases(dict(spec, seed=6))] != [c.values for c in cs]


# ----------------------------------------------------------------------------- outputs
def test_outputs_equal_the_public_functions():
    res = run_study(PREDICT_SPEC, client="serial")
    df = res.to_frame()
    assert res.n_cases == 6 and res.n_failed == 0 and (df.error == "").all()
    row = df[(df.speed_mph == 10.0) & (df["param.k_susp_front"] == 1500.0) & (df.output == "predict_rms")]
    ref = linveh.predict_rms(0.000014, 10.0, vehicle="truck", params={"k_susp_front": 1500.0})
    got = dict(zip(row.channel, row.value))
    assert got == pytest.approx(ref, rel=1e-12)
    psd = linveh.predict_psd(0.000014, 10.0, vehicle="truck", params={"k_susp_front": 1500.0})
    band = df[(df.speed_mph == 10.0) & (df["param.k_susp_front"] == 1500.0)
              & (df.quantity == "band_rms_2-10Hz") & (df.channel == "bounce")].value.item()
    assert band == pytest.approx(psd.rms((2.0, 10.0))["bounce"], rel=2e-3)
    wk = df[(df.quantity == "weighted_rms_Wk") & (df.speed_mph == 10.0) & (df["param.k_susp_front"] == 1500.0)]
    assert wk.unit.item() == "m/s^2" and 0.1 < wk.value.item() < 100


def test_simulate_rows_equal_linveh_simulate(serial_sim):
    df = serial_sim.to_frame()
    c = next(c for c in cases(SIM_SPEC) if c.values["param.c_susp"] == 24.0 and c.values["speed_mph"] == 10.0
             and c.values["replicate"] == 1)
    params = linveh.default_params("trailer").replace(c_susp=24.0)
    r = linveh.simulate("trailer", 10.0, 0.000232, soil="seed", duration_s=4.0, discard_s=1.0, seed=c.seed,
                        params=params)
    mine = df[(df.case == c.index) & (df.output == "simulate")]
    rms = mine[mine.quantity == "rms"]
    assert dict(zip(rms.channel, rms.value)) == r.rms()
    sep = mine[mine.quantity == "separation_fraction"]
    assert dict(zip(sep.channel, sep.value)) == r.separation_fraction
    assert mine[mine.quantity == "peak"].set_index("channel").value["bounce"] == np.max(np.abs(r.outputs[0]))
    assert set(mine.quantity) == {"rms", "peak", "separation_fraction", "weighted_rms_Wk"}


def test_a_raising_case_is_recorded_and_the_others_complete_serially():
    res = run_study(FAULT_SPEC, client="serial")
    df = res.to_frame()
    assert res.n_failed == 1
    bad = df[df["param.k_tire"] == 0.0]
    assert len(bad) == 2 and bad.value.isna().all()
    assert bad.error.str.startswith("ArgumentError: ").all() and bad.error.str.contains("k_tire").all()
    good = df[df["param.k_tire"].isna()]
    assert (good.error == "").all() and good.value.notna().all() and set(good.case) == {0, 2}


# ----------------------------------------------------------------------------- files and resume
def test_streamed_file_resumes_after_truncation_without_redoing_cases(tmp_path, monkeypatch):
    out = tmp_path / "r.csv"
    full = run_study(PREDICT_SPEC, client="serial", out=out)
    ref = _frame(full)
    text = out.read_bytes()
    out.write_bytes(text[: int(len(text) * 0.55)])          # cut mid-way, inside a line
    rows = list(read_rows(out))
    complete = {k for k in {r["case_key"] for r in rows}
                if sum(r["case_key"] == k for r in rows) == next(r["case_rows"] for r in rows if r["case_key"] == k)}
    assert 0 < len(complete) < 6
    computed = []
    real = study_runner.compute_case
    monkeypatch.setattr(study_runner, "compute_case", lambda spec, c: computed.append(c.key) or real(spec, c))
    res = run_study(PREDICT_SPEC, client="serial", out=out)
    assert sorted(computed) == sorted({c.key for c in cases(PREDICT_SPEC)} - complete)
    assert res.n_run == len(computed) and res.n_cases == 6
    pd.testing.assert_frame_equal(_frame(res), ref)
    computed.clear()
    run_study(PREDICT_SPEC, client="serial", out=out)       # complete file: nothing to redo
    assert computed == []


def test_resume_refuses_a_file_of_another_study(tmp_path):
    out = tmp_path / "r.csv"
    run_study(PREDICT_SPEC, client="serial", out=out)
    with pytest.raises(ValueError, match="another study seed"):
        run_study(dict(PREDICT_SPEC, seed=2), client="serial", out=out)
    with pytest.raises(ValueError, match="not in this study"):
        run_study(dict(PREDICT_SPEC, vary={"speed_mph": [5.0], "param.k_susp_front": [1000.0]}), client="serial",
                  out=out)


def test_bad_client_and_out_are_named(tmp_path):
    with pytest.raises(ValueError, match=r"client: expected None .* got int"):
        run_study(PREDICT_SPEC, client=5)
    with pytest.raises(ValueError, match=r"out: expected a \.csv or \.parquet file"):
        run_study(PREDICT_SPEC, client="serial", out=tmp_path / "r.xlsx")


def test_parquet_output(tmp_path):
    pytest.importorskip("pyarrow")
    out = tmp_path / "r.parquet"
    res = run_study(PREDICT_SPEC, client="serial", out=out)
    assert out.exists() and not (tmp_path / "r.parquet.partial.csv").exists()
    pd.testing.assert_frame_equal(_frame(res), _frame(run_study(PREDICT_SPEC, client="serial")),
                                  check_dtype=False)


def test_without_dask_and_pandas_studies_run_serially_with_a_note(monkeypatch):
    real_import = builtins.__import__

    def no_dask(name, *a, **kw):
        if name.split(".")[0] in ("distributed", "dask", "pandas"):
            raise ImportError(f"No module named {name!r} (simulated)")
        return real_import(name, *a, **kw)

    monkeypatch.setattr(builtins, "__import__", no_dask)
    monkeypatch.delitem(sys.modules, "distributed", raising=False)
    assert not study_runner.dask_available()
    with pytest.warns(RuntimeWarning, match="dask.distributed is not installed"):
        res = run_study(PREDICT_SPEC)                   # client=None: would be local worker processes
    assert res.where == "serial" and any("ran serially" in n for n in res.notes)
    assert res.n_cases == 6 and res.n_failed == 0 and len(list(res.rows())) == 60
    with pytest.raises(ImportError, match="to_frame needs pandas"):
        res.to_frame()
    with pytest.raises(ValueError, match="needs dask.distributed"):
        run_study(PREDICT_SPEC, client="tcp://127.0.0.1:1")


def test_cli_study_progress_and_named_spec_error(tmp_path, capsys):
    from linveh.cli import main
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(PREDICT_SPEC))
    assert main(["study", str(spec), "--serial", "--out", str(tmp_path / "o.csv")]) == 0
    cap = capsys.readouterr()
    assert "6/6 cases" in cap.err and "cases/s" in cap.err and "left" in cap.err
    assert "6 cases (6 run now" in cap.out
    assert (tmp_path / "o.csv").read_text().count("\n") == 1 + 6 * 10      # 3 rms + 2x3 bands + Wk per case
    spec.write_text(json.dumps({**PREDICT_SPEC, "vary": {"speed_mph": "fast"}}))
    assert main(["study", str(spec), "--serial"]) == 2
    assert "study spec key 'vary.speed_mph': expected a non-empty list of values" in capsys.readouterr().err
    assert main(["study", str(spec), "--serial", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "at most one of --serial and --scheduler" in capsys.readouterr().err


# ----------------------------------------------------------------------------- on a LocalCluster
@pytest.fixture(scope="module")
def cluster_client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=logging.ERROR)
    client = distributed.Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


@pytest.mark.slow
def test_cluster_results_identical_to_serial(cluster_client, serial_sim):
    res = run_study(SIM_SPEC, client=cluster_client)
    assert res.where.startswith("dask") and res.n_failed == 0
    pd.testing.assert_frame_equal(_frame(res), _frame(serial_sim), check_exact=True)


@pytest.mark.slow
def test_cluster_raising_case_recorded_others_complete(cluster_client):
    df = run_study(FAULT_SPEC, client=cluster_client).to_frame()
    ref = run_study(FAULT_SPEC, client="serial").to_frame()
    pd.testing.assert_frame_equal(df.drop(columns="time_s"), ref.drop(columns="time_s"))
    assert set(df[df.error != ""].case) == {1} and (df[df.case != 1].error == "").all()


@pytest.mark.slow
def test_cluster_resume_from_partial_file(cluster_client, serial_sim, tmp_path):
    out = tmp_path / "p.csv"
    lines = serial_sim.path.read_text().splitlines(keepends=True)
    out.write_text("".join(lines[: len(lines) // 2]) + lines[len(lines) // 2][:7])   # half, and a cut line
    res = run_study(SIM_SPEC, client=cluster_client, out=out)
    assert 0 < res.n_run < 8 and any("resumed" in n for n in res.notes)
    pd.testing.assert_frame_equal(_frame(res), _frame(serial_sim), check_exact=True)


@pytest.mark.slow
def test_cli_study_on_a_scheduler_address(cluster_client, tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(PREDICT_SPEC))
    addr = cluster_client.scheduler_info()["address"]
    from linveh.cli import main
    assert main(["study", str(spec), "--scheduler", addr, "--out", str(tmp_path / "o.csv")]) == 0
    cap = capsys.readouterr()
    assert f"dask scheduler {addr}" in cap.out and "6/6 cases" in cap.err


@pytest.mark.slow
def test_cluster_worker_killed_mid_study_completes(cluster_client, serial_sim, tmp_path):
    killed = []

    def kill_one(done, total, elapsed):
        if done >= 2 and not killed:
            busy = [w for w, keys in cluster_client.processing().items() if keys]
            addr = busy[0] if busy else list(cluster_client.scheduler_info()["workers"])[0]
            killed.append(addr)
            try:
                cluster_client.run(os._exit, 1, workers=[addr])
            except Exception:       # the worker dies before answering
                pass

    res = run_study(SIM_SPEC, client=cluster_client, out=tmp_path / "k.csv", progress=kill_one, batch_size=1)
    assert killed and killed[0] not in cluster_client.scheduler_info()["workers"]
    assert res.n_cases == 8 and res.n_run == 8 and res.n_failed == 0
    pd.testing.assert_frame_equal(_frame(res), _frame(serial_sim), check_exact=True)
