"""linveh.io.save_measurements: a set written and read back is the same set (notes, nested file
names, a vehicle given as a description), and MeasurementSet's summary line."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from linveh.io import load_measurements, save_measurements, seed_measurements
from linveh.vehicles import get_vehicle

TRAILER_TOML = Path(__file__).resolve().parents[1] / "linveh" / "vehicles" / "data" / "trailer.toml"


def _nested(ms):
    """The seed's trailer set with notes everywhere and its run file in a sub-folder."""
    surfaces = {k: dataclasses.replace(s, notes={"lane": k}) for k, s in ms.surfaces.items()}
    runs = [dataclasses.replace(r, csv=f"runs/2026/{r.id}.csv", notes=f"note of {r.id}") for r in ms.runs]
    return dataclasses.replace(ms, surfaces=surfaces, runs=runs, notes={"campaign": "test", "n": 1})


def test_notes_and_nested_files_survive_a_round_trip(tmp_path):
    ms = _nested(seed_measurements("trailer"))
    folder = save_measurements(ms, tmp_path / "deep" / "er" / "set")     # parents created
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["notes"] == {"campaign": "test", "n": 1}
    assert manifest["surfaces"]["hard"]["notes"] == {"lane": "hard"}
    assert manifest["runs"][0]["notes"] == "note of table_C1" and manifest["runs"][0]["csv"] == "runs/2026/table_C1.csv"
    assert (folder / "manifest.json").read_text().startswith('{\n  "vehicle": "trailer"')     # indented, readable
    back = load_measurements(folder)
    assert back.notes == ms.notes and back.surfaces["soft"].notes == {"lane": "soft"}
    assert back.runs[0].notes == "note of table_C1"
    assert back.runs[0].data.rows == ms.runs[0].data.rows
    with pytest.raises(FileExistsError, match="would overwrite manifest.json"):
        save_measurements(ms, folder)


def test_a_set_without_notes_writes_none(tmp_path):
    ms = seed_measurements("trailer")
    bare = dataclasses.replace(ms, notes=None, surfaces={k: dataclasses.replace(s, notes=None)
                                                         for k, s in ms.surfaces.items()})
    manifest = json.loads((save_measurements(bare, tmp_path / "set") / "manifest.json").read_text())
    assert "notes" not in manifest and all("notes" not in s for s in manifest["surfaces"].values())


@pytest.mark.parametrize("vehicle_file, written", [(None, "vehicle.json"), ("my_trailer.toml", "my_trailer.json"),
                                                    ("cars/my.trailer.TOML", "cars/my.trailer.json"),
                                                    ("mine.JSON", "mine.JSON")])
def test_a_vehicle_object_is_written_as_its_description(tmp_path, vehicle_file, written):
    """A user's vehicle (here the trailer under another name) goes into the set as a JSON description."""
    toml = tmp_path / "my_trailer.toml"
    toml.write_text(TRAILER_TOML.read_text().replace('name = "trailer"', 'name = "my_trailer"', 1))
    ms = dataclasses.replace(seed_measurements("trailer"), vehicle=get_vehicle(toml), vehicle_file=vehicle_file)
    folder = save_measurements(ms, tmp_path / "set")
    assert json.loads((folder / "manifest.json").read_text())["vehicle"] == written
    desc = json.loads((folder / written).read_text())
    assert desc["name"] == "my_trailer" and {p["name"] for p in desc["parameters"]} >= {"m_body", "k_tire"}
    back = load_measurements(folder)
    assert back.vehicle.name == "my_trailer"
    assert np.allclose(back.vehicle.structure().M, get_vehicle("trailer").structure().M, rtol=1e-12)


def test_repr_names_the_vehicle_surfaces_and_runs():
    assert repr(seed_measurements("trailer")) == "MeasurementSet(trailer, surfaces=['hard', 'soft'], runs=[table_C1:rms])"
