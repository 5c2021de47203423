"""The notebook-style example of docs/python runs and draws its figure."""

import subprocess
import sys

from conftest import REPO


def test_the_example_runs_and_plots(tmp_path):
    script = REPO / "docs" / "python" / "sweep_example.py"
    done = subprocess.run(
        [sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, check=True
    )
    assert "525 landings" in done.stdout, done.stdout
    png = tmp_path / "sweep_example.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000
