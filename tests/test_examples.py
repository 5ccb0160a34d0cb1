"""The Python example scripts run and write their figures (non-empty PNGs)."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("script, figures", [
    ("demo.py", []),
    ("motion_frames.py", ["frames.png", "projected.png"]),
    ("path_following.py", ["path_following.png"]),
    ("dmoc_orbit.py", ["dmoc_orbit.png"]),
    ("dmoc_two_link.py", ["dmoc_two_link.png"]),
    ("dmoc_puma.py", ["dmoc_puma.png"]),
])
def test_example_writes_its_figures(tmp_path, script, figures):
    res = subprocess.run([sys.executable, str(ROOT / "examples" / script), str(tmp_path)], capture_output=True,
                         text=True, cwd=tmp_path, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    for name in figures:
        png = tmp_path / name
        assert png.exists() and png.stat().st_size > 10_000, name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
