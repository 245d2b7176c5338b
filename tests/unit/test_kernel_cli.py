"""Tests of ``sphrun kernels`` (table, --json, --plot) and of the plots."""

from __future__ import annotations

import json
import math
import sys

import pytest
from click.testing import CliRunner

from sphrun import kernels as K
from sphrun.kernels import checks as KC
from sphrun.cli.kernels import kernels
from sphrun.errors import SphrunError


def _runner():
    try:
        return CliRunner(mix_stderr=False)
    except TypeError:  # click >= 8.2 always keeps stderr apart
        return CliRunner()


def test_json_document():
    res = _runner().invoke(kernels, ["--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)  # stdout holds the JSON document alone
    assert isinstance(doc, list) and len(doc) == len(K.KERNELS)
    by_name = {k["name"]: k for k in doc}
    for name, code in (("cubic_spline", 0), ("quintic", 1), ("quadratic", 2), ("quartic", 3), ("lucy", 10),
                       ("gaussian", 11), ("wendland_c2", 12), ("wendland_c4", 13), ("wendland_c6", 14)):
        assert by_name[name]["code"] == code
    for k in doc:
        assert len(k["alpha"]) == 3
        assert set(k["properties"]) == set(KC.PROPERTY_NAMES)
        for p in k["properties"].values():
            assert {"value", "ok"} <= set(p)
            assert isinstance(p["ok"], bool)
    cubic = by_name["cubic_spline"]
    assert cubic["support"] == 2.0
    assert cubic["alpha"] == pytest.approx([2 / 3, 10 / (7 * math.pi), 1 / math.pi])
    assert cubic["neighbours"]["3d"] == 56
    assert by_name["quintic"]["neighbours"]["3d"] == 178
    assert by_name["gaussian_paper"]["support"] is None
    assert by_name["quadratic"]["properties"]["smoothness"]["ok"] is False
    assert by_name["quadratic"]["properties"]["smoothness"]["value"] == pytest.approx(0.75)


def test_table_output():
    res = _runner().invoke(kernels, [], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    out = res.stdout
    for k in K.KERNELS.values():
        assert k.name in out
    assert "FAIL" in out and "ok" in out
    assert "theta'(0) = -0.75" in out


def test_plot_directory(tmp_path, monkeypatch):
    full = KC.accuracy_study
    monkeypatch.setattr(KC, "accuracy_study",
                        lambda: full(kids=(K.CUBIC, K.WENDLAND_C2), hs=(1.2, 2.0), block={1: 15, 2: 13, 3: 11}))
    out = tmp_path / "out"
    res = _runner().invoke(kernels, ["--plot", str(out)])
    assert res.exit_code == 0, res.output
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert len(pngs) == len(K.KERNELS) + 1 + 3
    assert "kernels_overlay.png" in pngs and "accuracy_3d.png" in pngs
    assert "kernel_000_cubic_spline.png" in pngs
    for p in out.glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert p.stat().st_size > 10_000


def test_kernel_figure_labels():
    pytest.importorskip("matplotlib")
    from sphrun.kernels import plots as KP

    for kid in (K.CUBIC, K.GAUSSIAN_PAPER):
        fig = KP.kernel_figure(kid)
        ax = fig.axes[0]
        assert K.KERNELS[kid].name in ax.get_title()
        assert ax.get_xlabel() and ax.get_ylabel()
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert len(labels) >= 3
    fig = KP.overlay_figure(list(K.KERNELS))
    assert all(ax.get_xlabel() and ax.get_ylabel() for ax in fig.axes)
    assert len(fig.axes[0].get_legend().get_texts()) == len(K.KERNELS)


def test_missing_matplotlib_message(monkeypatch):
    from sphrun.kernels import plots as KP

    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import now raises ImportError
    with pytest.raises(SphrunError, match=r"pip install 'sphrun\[plot\]'"):
        KP.write_all("unused-dir")
