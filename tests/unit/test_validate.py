"""sphrun validate: cases run, tables against references, tolerance verdicts, the report."""

from pathlib import Path

import pytest

from sphrun.study import validate as V

ROOT = Path(__file__).resolve().parents[2]


def test_every_committed_case_loads():
    names = sorted(p.stem for p in V.CASES.glob("*.yaml"))
    assert {"taylor_bar_forms", "elastic_bar", "wilkins_guinan_al"} <= set(names)
    for n in names:
        case = V.load_case(n)
        for spec in case["runs"].values():
            path = spec["generate"][0] if "generate" in spec else spec["deck"]
            assert (ROOT / path).exists(), path
        ref = case.get("reference")
        assert ref in case["runs"] or "reference_values" in case or (V.REFS / f"{ref}.json").is_file(), n


def test_case_run_table_verdicts_report(tmp_path):
    case = {"name": "tiny", "title": "tiny elastic bar",
            "runs": {"a": {"deck": "decks/elastic_bar.yaml", "set": ["CONTROL_TERMINATION.ENDTIM=2.0e-6"],
                           "fields": False}},
            "reference_label": "made-up values", "reference_values": {"energy_ratio": 1.0, "peak_wall_force": 1.0e9},
            "quantities": ["energy_ratio", "peak_wall_force"], "tolerances": {"energy_ratio": 1, "peak_wall_force": 1}}
    dirs = V.run_case(case, runs_dir=tmp_path, log=lambda m: None)
    assert (dirs["a"] / "run.json").exists()
    again = V.run_case(case, runs_dir=tmp_path, reuse=True, log=lambda m: pytest.fail("reran a finished run"))
    assert again == dirs
    tab = V.table(case, dirs)
    row = tab["rows"][0]
    assert abs(row["error_pct"]["energy_ratio"]) < 1.0
    assert row["error_pct"]["peak_wall_force"] == pytest.approx(100 * (row["values"]["peak_wall_force"] / 1e9 - 1))
    v = V.verdicts(case, tab)
    assert any("energy_ratio" in s and "PASS" in s for s in v)
    assert any("peak_wall_force" in s and "FAIL" in s for s in v)
    text = V.report([case], [tab], [dirs], path=tmp_path / "report.md")
    assert "## tiny elastic bar" in text and "Er. [%]" in text and (tmp_path / "report.md").exists()
    # a command that runs another case only keeps this case's section as it was, in the cases' order
    other = dict(case, name="other", title="another case")
    text2 = V.report([other], [tab], [dirs], path=tmp_path / "report.md", order=[other, case])
    kept = V._sections(text)["tiny elastic bar"]
    assert V._sections(text2)["tiny elastic bar"] == kept
    assert text2.index("## another case") < text2.index("## tiny elastic bar")


def test_generated_deck_of_a_case(tmp_path):
    from sphrun.deck import load_deck
    from sphrun.errors import DeckError

    case = {"name": "gen", "runs": {"c": {"generate": ["validation/cases/tensile_block.py", "--rate=-1e3",
                                                       "--n", "10", "4", "4"]}}}
    deck = V.deck_of(case, "c", runs_dir=tmp_path)
    assert deck == tmp_path / "gen" / "c.k"
    d = load_deck(deck)
    assert len(d.first("NODE").rows) == 160 and "compression" in d.title
    bad = {"name": "gen", "runs": {"c": {"generate": ["validation/cases/tensile_block.py", "--mode", "shear"]}}}
    with pytest.raises(DeckError, match="tensile_block.py failed"):
        V.deck_of(bad, "c", runs_dir=tmp_path)


def test_an_interrupted_run_stops_the_validate_command(tmp_path, monkeypatch):
    """Ctrl-C or SIGTERM during a case's run ends that run 'interrupted'; validate must stop there, not go
    on to the next run (it did: a SIGTERM'd validate ran its next case)."""
    from types import SimpleNamespace

    from sphrun import api

    calls = []

    def fake_run(deck, outdir, *a, **k):
        calls.append(outdir)
        return SimpleNamespace(stop_reason="interrupted")

    monkeypatch.setattr(api, "run", fake_run)
    case = {"name": "two", "runs": {"a": {"deck": "decks/elastic_bar.yaml"}, "b": {"deck": "decks/elastic_bar.yaml"}}}
    with pytest.raises(KeyboardInterrupt):
        V.run_case(case, runs_dir=tmp_path, log=lambda m: None)
    assert len(calls) == 1


def test_studies_section_lists_each_study_with_its_command(tmp_path):
    (tmp_path / "b_forms.yaml").write_text("title: FORMs\ndescription: six FORMs\n"
                                           "command: sphrun sweep decks/taylor_bar.yaml --vary CONTROL_SPH.FORM=0,1\n"
                                           "discussion: FORM 1 is closest\n")
    (tmp_path / "b_forms.md").write_text("# sphrun sweep\n")
    (tmp_path / "a_kernels.yaml").write_text("title: kernels\ncommand: sphrun sweep x.k --vary SECTION_SPH.SPHKERN=0,1\n")
    text = "\n".join(V.studies_section(tmp_path))
    assert text.index("### kernels") < text.index("### FORMs")
    assert "```bash\nsphrun sweep decks/taylor_bar.yaml --vary CONTROL_SPH.FORM=0,1\n```" in text
    assert "Table: [studies/b_forms.md](studies/b_forms.md)\n" in text
    assert "Table: [studies/a_kernels.md](studies/a_kernels.md) (not run yet)" in text
    assert "six FORMs" in text and "FORM 1 is closest" in text
    assert V.studies_section(tmp_path / "none") == []


def test_committed_studies_have_a_sweep_command():
    for p in sorted(V.STUDIES.glob("*.yaml")):
        import yaml

        spec = yaml.safe_load(p.read_text())
        assert "sphrun sweep " in spec["command"].strip().splitlines()[0] and spec["title"]
        assert p.with_suffix(".md").exists(), p
