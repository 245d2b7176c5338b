"""Logging through `logging` with rich's handler (-v/-q) and the progress bar's smoothed rates."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import pytest

from sphrun import log
from sphrun.cli import main
from sphrun.cli.progress import Rates, _clock

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _library_logging():
    yield
    for h in list(log.LOGGER.handlers):  # back to the library's default handler
        log.LOGGER.removeHandler(h)
    log.LOGGER.addHandler(log._default)
    log.LOGGER.setLevel(logging.INFO)


def test_constant_rate_gives_the_exact_eta_and_particle_steps():
    r = Rates(tau=5.0)
    for k in range(11):  # 1e-6 simulated s and 10 cycles per wall second, 4000 particles
        r.update(wall=float(k), t=1e-6 * k, cycle=10 * k, points=4000)
    assert r.eta(1e-5, 3e-5) == pytest.approx(20.0, rel=1e-12)
    assert r.step_rate == pytest.approx(40000.0, rel=1e-12)
    assert _clock(3725.0) == "1:02:05" and _clock(None) == "-:--:--"


def test_eta_is_smoothed_against_one_slow_interval():
    r = Rates(tau=5.0)
    t = 0.0
    for k in range(20):
        t += 1e-6
        r.update(wall=float(k), t=t, cycle=k, points=1)
    before = r.eta(t, 1e-4)
    r.update(wall=20.0 + 3.0, t=t + 1e-6, cycle=20, points=1)  # one interval 4x slower (a field state written)
    after = r.eta(t + 1e-6, 1e-4)
    raw = (1e-4 - t - 1e-6) / (1e-6 / 4.0)  # what the last interval alone would say
    assert before < after < raw and (after - before) / before < 0.8 * (raw - before) / before
    assert math.isfinite(after)


def test_quiet_hides_info_and_verbose_shows_debug(tmp_path, capsys):
    src = ROOT / "decks" / "elastic_bar.yaml"
    assert main(["convert", str(src), str(tmp_path / "a.k")]) == 0
    assert "wrote" in capsys.readouterr().err and (tmp_path / "a.k").exists()
    assert main(["-q", "convert", str(src), str(tmp_path / "b.k")]) == 0
    assert "wrote" not in capsys.readouterr().err and (tmp_path / "b.k").exists()
    assert main(["-v", "convert", str(src), str(tmp_path / "c.k")]) == 0
    assert log.LOGGER.isEnabledFor(logging.DEBUG)
    from rich.logging import RichHandler

    assert any(isinstance(h, RichHandler) for h in log.LOGGER.handlers)


def test_library_warnings_are_plain_lines_and_kept_for_run_log(capsys):
    log.reset()
    log.warn("something odd in the deck")
    assert "warning: something odd in the deck" in capsys.readouterr().err
    assert log.messages() == ["warning: something odd in the deck"]
    log.reset()


def test_progress_bar_draws_percentage_eta_and_speed():
    import io

    import numpy as np
    from rich.console import Console

    from sphrun.cli.progress import RunProgress
    from sphrun.solver.state import State

    bar = RunProgress(interval=0.0)
    buf = io.StringIO()
    bar.progress.live.console = Console(file=buf, width=200, force_terminal=False)
    st = State(x=np.zeros((100, 3)), t=0.0, cycle=0, dt=1e-7)
    st.endtim = 1e-5
    with bar:
        for k in range(1, 4):
            st.t, st.cycle = k * 1e-6, k * 10
            bar(st)
        task = bar.progress.tasks[0]
        assert task.total == 1e-5 and task.percentage == pytest.approx(30.0)
        assert task.fields["eta"] != "-:--:--" and task.fields["speed"] != "-"
