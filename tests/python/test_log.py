"""forcelab.run against the command line: the same scenario gives the same log.csv values, column
by column, and the log's columns are numpy views of the types the log record holds."""

from __future__ import annotations

import gc

import numpy as np
import pytest

import forcelab
from conftest import SANITIZED, SCENARIOS, cli, read_csv


def to_chars(x: float, kind: type) -> str:
    """A number as log.csv prints it: C++ std::to_chars(first, last, value) for float (float32
    columns) or double (t), that is printf's %f or %e, whichever is shorter (a tie: %f), with the
    fewest significant digits that read back to the same value; 0 without a sign ("-0" is not
    written)."""
    v = kind(x)
    if v == 0:
        return "0"
    sci = np.format_float_scientific(v, unique=True, trim="-")  # shortest digits, e.g. -1.25e-05
    sign = "-" if sci.startswith("-") else ""
    mantissa, exp_text = sci.lstrip("-").split("e")
    exp = int(exp_text)
    digits = mantissa.replace(".", "")
    e_form = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    e_form += ("e-" if exp < 0 else "e+") + f"{abs(exp):02d}"
    if exp >= len(digits) - 1:
        f_form = str(int(abs(float(v))))  # an integer: %f prints it exactly
    elif exp >= 0:
        f_form = digits[: exp + 1] + "." + digits[exp + 1 :]
    else:
        f_form = "0." + "0" * (-exp - 1) + digits
    return sign + (f_form if len(f_form) <= len(e_form) else e_form)


def test_formatter_knows_the_cli_rules():
    # Cases the log holds, as std::to_chars prints them (checked against libstdc++ 12 by hand).
    assert to_chars(0.1, np.float32) == "0.1"
    assert to_chars(1e-4, np.float32) == "1e-04"
    assert to_chars(0.001, np.float32) == "0.001"  # a tie: %f
    assert to_chars(-2.5, np.float32) == "-2.5"
    assert to_chars(100.0, np.float32) == "100"
    assert to_chars(-0.0, np.float32) == "0"
    assert to_chars(1 / 300, float) == "0.0033333333333333335"
    assert to_chars(1.5e-7, np.float32) == "1.5e-07"


# Scenarios that reach every kind of column: the default press; force steps with a strategy
# switch and a gain change (controller and event columns change); the Panda (seven Tau columns);
# an override and a seed through --set.
CASES = [
    ("default.yaml", {}),
    ("force_steps.yaml", {}),
    ("panda/impact.yaml", {}),
    ("default.yaml", {"seed": 7, "controller.type": "pi", "surface.stiffness": 3e4}),
]
if SANITIZED:
    CASES = CASES[:3]  # the fourth runs the same code as the first, at the sanitizers' cost


@pytest.mark.parametrize("name,overrides", CASES)
def test_python_log_equals_cli_log_csv(tmp_path, name, overrides):
    path = SCENARIOS / name
    sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={forcelab._yaml(v)}")]
    cli("--headless", "--quiet", "--scenario", str(path), "--out", str(tmp_path / "cli"), *sets)
    header, rows = read_csv(tmp_path / "cli" / "log.csv")
    run = forcelab.run(path, set=overrides)

    assert list(run.log) == header  # the same columns, in the same order
    assert run.rows == len(rows)
    assert all(len(a) == len(rows) for a in run.log.values())
    cells = list(zip(*rows))
    for k, name_ in enumerate(header):
        col = run.log[name_]
        if name_ == "t":
            mine = [to_chars(x, float) for x in col]
        elif col.dtype == np.float32:
            mine = [to_chars(x, np.float32) for x in col]
        elif col.dtype == object:
            mine = list(col)
        else:
            mine = [str(int(x)) for x in col]
        assert mine == list(cells[k]), f"column {name_} differs from log.csv"

    # Run.write is the CLI's writer: log.csv byte for byte.
    run.write(tmp_path / "py")
    assert (tmp_path / "py" / "log.csv").read_bytes() == (tmp_path / "cli" / "log.csv").read_bytes()


def test_columns_are_typed_views_on_the_run():
    run = forcelab.run(SCENARIOS / "default.yaml")
    log = run.log
    n = run.rows
    assert n == 1201  # 4 s at 300 Hz, both ends included
    assert log["t"].dtype == np.float64
    for name, a in log.items():
        assert a.shape == (n,), name
        assert not a.flags.writeable, name
        if name.split("[")[0] in ("RefForc", "MezForc", "Filter_Forc", "Fdot", "MezXVel", "MezP",
                                  "TrueForc", "Tau", "RefP"):
            assert a.dtype == np.float32, name
    assert log["contact"].dtype == np.bool_
    assert log["SHybrid[2]"].dtype == np.uint8
    assert log["controller"].dtype == object and set(log["controller"]) == {"integral"}
    assert sum(1 for c in log if c.startswith("Tau[")) == 6
    # Views, not copies: every number column strides over the same ring (one row per stride).
    ring = log["t"]
    stride = ring.strides[0]
    assert stride >= 8 * (1 + 6 * 6 // 2)  # a row holds at least t and the six signals
    for name in ("RefForc[0]", "TrueForc[2]", "Tau[5]", "RefP[2]", "contact"):
        assert log[name].strides == (stride,)
        assert log[name].base is not None and not log[name].flags.owndata
        # The same rows: the column starts inside the ring's first row, at its field's offset.
        offset = log[name].__array_interface__["data"][0] - ring.__array_interface__["data"][0]
        assert 0 < offset < stride, name
    # The physics, read from the views: the press reaches contact and holds about 10 N (README).
    assert log["contact"][-1]
    assert abs(float(log["TrueForc[2]"][-300:].mean()) - 10.0) < 0.5


def test_a_column_outlives_its_run():
    run = forcelab.run(SCENARIOS / "default.yaml", set={"duration": 0.5})
    force = run.log["TrueForc[2]"]
    before = force.copy()
    del run
    gc.collect()
    assert np.array_equal(force, before)  # the array keeps the run's ring alive


def test_summary_and_metrics_are_the_clis(tmp_path):
    path = SCENARIOS / "default.yaml"
    cli("--headless", "--quiet", "--scenario", str(path), "--out", str(tmp_path / "a"))
    cli("compare", str(tmp_path / "a"), "--out", str(tmp_path / "c"), check=False)
    import json

    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    compare = json.loads((tmp_path / "c" / "compare.json").read_text())
    run = forcelab.run(path)
    timing = {"wall_s", "realtime_factor", "cycle_us", "expect_wall_s"}  # this run's, not the CLI's
    assert set(run.summary) == set(summary)
    assert {k: v for k, v in run.summary.items() if k not in timing} == {
        k: v for k, v in summary.items() if k not in timing
    }
    (entry,) = compare.values()
    assert run.metrics == entry  # the metrics module on the ring = on log.csv (README "Metrics")
    assert set(run.metrics["z"]) == {"peak_force", "overshoot", "settle_time", "steady_error",
                                     "ringing_rms", "contact_losses", "first_contact", "why"}
    assert run.metrics["z"]["why"] is None  # the default press settles: every measure has a value


def test_to_pandas():
    pandas = pytest.importorskip("pandas")
    run = forcelab.run(SCENARIOS / "default.yaml", set={"duration": 0.5})
    df = run.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == list(run.log)
    assert len(df) == run.rows
    assert df["TrueForc[2]"].dtype == np.float32
    assert np.array_equal(df["MezForc[2]"].to_numpy(), run.log["MezForc[2]"])
