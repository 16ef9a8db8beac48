"""One formatting function for every number of the report: stated precision, no noise, no negative zero."""

import math

import numpy as np
import pytest

from linveh.numfmt import REL_NOISE, column_resolution, format_number, num
from linveh.report.core import CSV_DIGITS, MD_DIGITS, Table


@pytest.mark.parametrize("x, spec, res, want", [
    (0.12345678901, ".6g", 0.0, "0.123457"),
    (-0.0, ".4g", 0.0, "0"),
    (-1e-17, "+.3f", 0.0, "+0.000"),          # the "+0.000" -> "-0.000"
    (-0.0004, ".2f", 0.0, "0.00"),
    (-2.220446049250313e-14, ".6g", 3e-8, "0"),  # the "-2.220e-14" (round-off below the floor)
    (-2.220446049250313e-14, ".6g", 0.0, "-2.22045e-14"),   # without a floor it is a number
    (2.5e-8, ".6g", 3e-8, "0"),
    (3.5e-8, ".6g", 3e-8, "3.5e-08"),
    (0.6777018617106298, ".6g", 0.0, "0.677702"),
    (0.6777018617098862, ".6g", 0.0, "0.677702"),   # the two machines agree
    (1.4e-5, ".6g", 0.0, "1.4e-05"),
    (0.004, ".0%", 0.0, "0%"),
    (-0.004, "+.0%", 0.0, "+0%"),
    (np.float64(2.5), ".3g", 0.0, "2.5"),
    (7, ".2f", 0.0, "7.00"),
    (math.nan, ".3f", 0.0, "nan"),
    (-math.inf, ".3f", 0.0, "-inf"),
])
def test_format_number(x, spec, res, want):
    assert format_number(x, spec, res) == want
    assert f"{num(x, res):{spec}}" == want


@pytest.mark.parametrize("bad", ["1.0", None, True, 1 + 2j])
def test_format_number_refuses_what_is_not_a_real_number(bad):
    with pytest.raises(TypeError, match="expected a real number"):
        format_number(bad)


def test_column_resolution_is_relative_to_the_largest_finite_cell():
    assert column_resolution([30.4, -2.2e-14, None, "x", True, math.nan]) == pytest.approx(30.4 * REL_NOISE)
    assert column_resolution(["a", None]) == 0.0


def _table(**kw):
    t = Table("t", "T", ["name", "rms_g", "change_pct", "ok"], **kw)
    t.add("a", 0.13396785840173336, -2.220446049250313e-14, True)
    t.add("b", 0.13217003014913212, -1.341984767129778, False)
    t.add("c", None, 30.39526997993507, np.bool_(True))
    return t


def test_table_csv_and_markdown_round_and_drop_noise(tmp_path):
    t = _table()
    text = t.write_csv(tmp_path).read_text().splitlines()
    assert text == ["name,rms_g,change_pct,ok", "a,0.133968,0,True", "b,0.13217,-1.34198,False",
                    "c,,30.3953,True"]
    md = t.markdown().splitlines()
    assert md[2:] == ["| a | 0.134 | 0 | yes |", "| b | 0.1322 | -1.342 | no |", "| c | — | 30.4 | yes |"]
    assert CSV_DIGITS == 6 and MD_DIGITS == 4
    # the raw numbers stay in the table (tests and assembly read them)
    assert t.rows[0][2] == -2.220446049250313e-14


def test_table_digits_and_resolution_per_column(tmp_path):
    t = _table(digits={"rms_g": 3}, resolution={"change_pct": 2.0})
    lines = t.write_csv(tmp_path).read_text().splitlines()
    assert lines[1:] == ["a,0.134,0,True", "b,0.132,0,False", "c,,30.3953,True"]
    assert t.markdown().splitlines()[3] == "| b | 0.132 | 0 | no |"     # Markdown: at most the column's digits
    t = _table(resolution=1.0)                                          # one floor for every column
    assert t.cells()[0][1:3] == ["0", "0"]


def test_report_text_formats_every_number_through_num():
    """A section's f-string number with a float spec goes through ``num()`` (format_number), so the text
    never shows ``-0.00`` or round-off; progress lines on stderr (``ctx.progress``) are exempt."""
    import ast
    import re
    from pathlib import Path
    import linveh.report
    float_spec = re.compile(r"^[+ ]?(\.\d+)?[fgeE%]$")
    bare = []
    for path in sorted(Path(linveh.report.__file__).parent.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        exempt = {id(n) for call in ast.walk(tree) if isinstance(call, ast.Call)
                  and getattr(call.func, "attr", None) == "progress" for n in ast.walk(call)}
        for node in ast.walk(tree):
            if not isinstance(node, ast.FormattedValue) or id(node) in exempt or node.format_spec is None:
                continue
            spec = "".join(v.value for v in node.format_spec.values if isinstance(v, ast.Constant))
            wrapped = isinstance(node.value, ast.Call) and getattr(node.value.func, "id", None) == "num"
            if float_spec.match(spec) and not wrapped:
                bare.append(f"{path.name}:{node.lineno}: {{{ast.unparse(node.value)}:{spec}}}")
    assert not bare, "numbers formatted without num(): " + "; ".join(bare)
