"""Each wrong value in a vehicle description gives one error naming file, entry, key, what was
expected and the line (linveh/vehicles/description.py), here pinned word for word; and a tire's own
lateral position survives ``to_dict``."""

from pathlib import Path

import pytest

from linveh.vehicles import VehicleDescriptionError
from linveh.vehicles.description import load_description

DATA = Path(__file__).resolve().parents[1] / "linveh" / "vehicles" / "data"
TRAILER = (DATA / "trailer.toml").read_text()
TRUCK = (DATA / "truck.toml").read_text()


def _error(tmp_path, text, name="v.toml"):
    p = tmp_path / name
    p.write_text(text)
    with pytest.raises(VehicleDescriptionError) as ei:
        load_description(p)
    msg = str(ei.value)
    assert msg.startswith(f"{p}: ") and msg.count("\n") == 0, msg
    return msg[len(f"{p}: "):]


@pytest.mark.parametrize("old, new, expected", [
    ('name = "trailer"\n', "", 'name: missing: every vehicle description has a name (e.g. name = "my_car")'),
    ("value = 915.0", "value = 0.0",
     "parameters[5] ('k_tire').value: must be > 0 (positive = true), got 0.0 (line {line})"),
    ('I_pitch = "I_body"', 'I_pitch = "I_body - m_body * hitch_arm * hitch_arm"',
     "bodies[0] ('body').I_pitch: inertia 'I_body - m_body * hitch_arm * hitch_arm' = -52811.99999999999 lb*s^2*in; a inertia must be >= 0 (line {line})"),
    ('k = "k_susp"', 'k = "k_susp - 2 * k_susp"',
     "suspensions[0] ('susp').k: spring rate 'k_susp - 2 * k_susp' = -320.0 lb/in; a spring rate must be >= 0 (line {line})"),
    ('c = "c_susp"', 'c = "c_susp - 2 * c_susp"',
     "suspensions[0] ('susp').c: damping 'c_susp - 2 * c_susp' = -16.0 lb*s/in; a damping must be >= 0 (line {line})"),
    ('k = "k_tire"', 'k = "0 * k_tire"',
     "tires[0] ('tire').k: tire spring rate '0 * k_tire' = 0.0 lb/in; a tire spring rate must be > 0 (line {line})"),
    ('mass = "m_body"', 'mass = "m_body +"',
     "bodies[0] ('body').mass: bad expression 'm_body +': unexpected end of the expression (line {line})"),
    ('[[coordinates]]\nname = "z_b"', '[[coordinates]]\nname = "m_body"',
     "coordinates[0] ('m_body').name: 'm_body' is also a parameter's name (line {line})"),
    ('[[bodies]]\nname = "body"', "[[bodies]]\nname = 5", "bodies[0].name: expected a string, got 5 (line {line})"),
])
def test_each_error_names_entry_key_expectation_and_line(tmp_path, old, new, expected):
    assert TRAILER.count(old) >= 1
    text = TRAILER.replace(old, new, 1)
    line = TRAILER[:TRAILER.index(old)].count("\n") + new.count("\n") + 1   # the key's line in the edited file
    msg = _error(tmp_path, text)
    assert msg == expected.format(line=line)
    assert msg.count("(line ") <= 1


def test_a_description_that_is_not_a_table(tmp_path):
    assert _error(tmp_path, "[1, 2]", "v.json") == "expected a table/object at the top, got [1, 2]"


def test_a_tires_lateral_position_survives_to_dict(tmp_path):
    p = tmp_path / "v.toml"
    p.write_text(TRAILER.replace("x_behind_front_in = 0\n", "x_behind_front_in = 0\ny_in = 0.5\n", 1))
    tire, = load_description(p).to_dict()["tires"]
    assert tire["y_in"] == 0.5
    p.write_text(TRAILER)
    assert "y_in" not in load_description(p).to_dict()["tires"][0]


@pytest.mark.parametrize("old, new, expected", [
    # the second entry of a section: its own line, not the first entry's with the same key
    ('[[suspensions]]\nname = "fr"\nk = "k_susp_front"', '[[suspensions]]\nname = "fr"\nk = "k_susp_front - 2 * k_susp_front"',
     "suspensions[1] ('fr').k: spring rate 'k_susp_front - 2 * k_susp_front' = -370.0 lb/in; a spring rate must be >= 0 "
     "(line {line})"),
    ('[[suspensions]]\nname = "fr"\nk = "k_susp_front"\nc = "c_susp_front"',
     '[[suspensions]]\nname = "fr"\nk = "k_susp_front"\nc = "c_susp_front - 2 * c_susp_front"',
     "suspensions[1] ('fr').c: damping 'c_susp_front - 2 * c_susp_front' = -7.0 lb*s/in; a damping must be >= 0 (line {line})"),
    ('name = "front_axle"\nmass = "m_axle_front"', 'name = "front_axle"\nmass = "m_axle_front *"',
     "bodies[1] ('front_axle').mass: bad expression 'm_axle_front *': unexpected end of the expression (line {line})"),
    ('name = "front_axle"\nmass = "m_axle_front"', 'name = "front_axle"\nmass = "m_axle_front / (1 - 1)"',
     "bodies[1] ('front_axle').mass: 'm_axle_front / (1 - 1)' divides by zero at the parameters' values "
     "(line {line})"),
])
def test_an_error_in_a_later_entry_names_its_own_line(tmp_path, old, new, expected):
    assert TRUCK.count(old) == 1, old
    line = TRUCK[:TRUCK.index(old)].count("\n") + new.count("\n") + 1
    assert _error(tmp_path, TRUCK.replace(old, new, 1)) == expected.format(line=line)


def test_an_undefined_name_is_located_once(tmp_path):
    old = 'mass = "m_body"'
    line = TRAILER[:TRAILER.index(old)].count("\n") + 1
    msg = _error(tmp_path, TRAILER.replace(old, 'mass = "m_bodyy"', 1))
    assert msg.startswith("bodies[0] ('body').mass: 'm_bodyy' names undefined parameter(s) 'm_bodyy'; defined: ")
    assert msg.endswith(f"(line {line})") and msg.count("(line ") == 1, msg
