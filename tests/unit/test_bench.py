"""``sphrun bench`` records the machine with every number (conventions page: cpu, simd, threading layer, commit)."""

import subprocess
from pathlib import Path

import pytest

from sphrun.study.bench import machine

ROOT = Path(__file__).resolve().parents[2]


def test_machine_names_cpu_simd_layer_and_commit():
    m = machine()
    assert set(m) == {"cpu", "simd", "threading_layer", "commit"}
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        text = cpuinfo.read_text()
        names = [ln.split(":", 1)[1].strip() for ln in text.splitlines() if ln.lower().startswith("model name")]
        if names:
            assert m["cpu"] == names[0]  # the kernel's own words for the CPU
        flags = set(next((ln.split(":", 1)[1].split() for ln in text.splitlines()
                          if ln.split(":")[0].strip() in ("flags", "Features")), []))
        assert set(m["simd"].split()) <= flags  # only extensions the CPU reports
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True)
    if head.returncode != 0:
        pytest.skip("not a git checkout")
    assert m["commit"].split("+")[0] == head.stdout.strip()
