"""The notebook API (sphrun.run, open_run, check, compare, read_deck) and the example of docs/python-api.md."""

from __future__ import annotations

import csv
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sphrun
from sphrun.errors import SphrunError

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "python-api.md"


def csv_columns(path: Path) -> dict[str, list[str]]:
    """The CSV's text cells by column (the standard library's reader, not pandas)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return {name: [r[k] for r in rows[1:]] for k, name in enumerate(rows[0])}


def assert_frame_equals_csv(frame: pd.DataFrame, path: Path):
    cols = csv_columns(path)
    assert list(frame.columns) == list(cols)
    assert len(frame) == len(next(iter(cols.values())))
    for name, cells in cols.items():
        try:
            expected = np.array([float(c) for c in cells])
        except ValueError:
            assert [str(v) for v in frame[name]] == cells
            continue
        np.testing.assert_array_equal(frame[name].to_numpy(dtype=float), expected)  # every bit


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    """Runs the page's code blocks in order in a folder holding a copy of decks/; returns (folder, namespace)."""
    work = tmp_path_factory.mktemp("api")
    shutil.copytree(ROOT / "decks", work / "decks")
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    assert len(blocks) >= 4
    ns: dict = {}
    import os

    old = os.getcwd()
    os.chdir(work)
    try:
        for b in blocks:
            exec(compile(b, str(DOC), "exec"), ns)  # noqa: S102 - the documentation's own example
    finally:
        os.chdir(old)
    return work, ns


def test_example_runs_and_frames_equal_csv(example):
    work, ns = example
    r = ns["r"]
    out = work / "tb.out"
    assert r.folder.resolve() == out.resolve() and r.run_info["stop_reason"] == "endtim"
    assert set(r.histories) == {"glstat", "nodout", "rwforc", "matsum"}
    for name in r.histories:
        assert_frame_equals_csv(r.histories[name], out / f"{name}.csv")
    head = ns["head"]
    nd = csv_columns(out / "nodout.csv")
    rows = [k for k, n in enumerate(nd["name"]) if n == "head"]
    np.testing.assert_array_equal(head["x-disp"].to_numpy(), [float(nd["x-disp"][k]) for k in rows])
    assert r.histories.points == ["head", "tail"]
    assert ns["head"]["time"].iloc[-1] == pytest.approx(3.0e-5, rel=0.05)


def test_example_fields_metrics_compare(example):
    work, ns = example
    r = ns["r"]
    text = (work / "tb.out" / "fields.pvd").read_text()
    times = [float(t) for t in re.findall(r'timestep="([^"]+)"', text)]
    assert r.fields.times == times and len(times) == 3  # 0, the 2e-5 state, the final 3e-5
    assert ns["last"].points.shape == (240, 3)
    assert r.fields.index_at(2.0e-5) == 1
    np.testing.assert_array_equal(ns["mid"].points, r.fields[1].points)
    assert r.metrics["head_ux_max"] == pytest.approx(np.abs(ns["head"]["x-disp"]).max(), rel=0, abs=0)
    table = ns["table"]
    assert list(table.columns) == ["run", "quantity", "value", "ref_value", "error_pct", "unit"]
    assert (table["error_pct"] == 0).all() and (table["value"] == table["ref_value"]).all()
    assert ns["model"]["particles"] == 240
    assert ns["again"].run_info == r.run_info


def test_set_accepts_a_mapping_or_strings_and_open_run_refuses_other_folders(tmp_path):
    from sphrun.api import set_list

    assert set_list({"CONTROL_SPH.FORM": 1, "CONTROL_TERMINATION.ENDTIM": 3e-5, "TITLE": "x"}) == \
        ["CONTROL_SPH.FORM=1", "CONTROL_TERMINATION.ENDTIM=3e-05", "TITLE=x"]
    assert set_list(["A.B=1"]) == ["A.B=1"] and set_list(None) == []
    with pytest.raises(SphrunError, match="not a sphrun output directory"):
        sphrun.open_run(tmp_path)
    rep = sphrun.check(ROOT / "decks" / "taylor_bar.yaml", set={"SPHRUN_SPH_CYLINDER.PITCH": 2.5})
    assert rep["particles"] == 240 and rep["overrides"]
