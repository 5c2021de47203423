"""Shared fixtures: the repository, the command (`target/release/touchdown`, built if it is
missing) and a way to run it, so each test compares the package with the command."""

import json
import math
import os
import struct
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def exe() -> Path:
    path = Path(os.environ.get("TOUCHDOWN_EXE", REPO / "target" / "release" / "touchdown")).resolve()
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "touchdown-cli"], cwd=REPO, check=True
        )
    return path


@pytest.fixture
def cli(exe, tmp_path):
    """Run the command in `tmp_path`; return (status, stdout, stderr)."""

    def run(*args, cwd=None):
        done = subprocess.run(
            [str(exe), *map(str, args)], cwd=cwd or tmp_path, capture_output=True, text=True
        )
        return done.returncode, done.stdout, done.stderr

    return run


def same_bits(a, b, where="") -> None:
    """Assert two JSON-like values are equal, every float to the bit (0.0 is not -0.0)."""
    if isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, float) and isinstance(b, float), (where, a, b)
        assert struct.pack("<d", a) == struct.pack("<d", b) or (math.isnan(a) and math.isnan(b)), (
            where,
            a,
            b,
        )
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), (where, list(a), list(b))
        for k in a:
            same_bits(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), (where, a, b)
        for i, (x, y) in enumerate(zip(a, b)):
            same_bits(x, y, f"{where}[{i}]")
    else:
        assert type(a) is type(b) and a == b, (where, a, b)


def read_json(path: Path):
    return json.loads(Path(path).read_text())
