"""Shared fixtures: the command-line tool beside the module, and a short synthetic sequence."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def mbtrack_cli():
    """Path of the `mbtrack` binary ($MBTRACK, else build/mbtrack)."""
    path = pathlib.Path(os.environ.get("MBTRACK", ROOT / "build" / "mbtrack"))
    if not path.exists():
        pytest.skip(f"no mbtrack binary at {path}")
    return path


@pytest.fixture(scope="session")
def synth_sequence(mbtrack_cli, tmp_path_factory):
    """A 40-frame synthetic RGB-D sequence (`mbtrack synth --frames 40 --seed 1`)."""
    out = tmp_path_factory.mktemp("seq") / "seq"
    subprocess.run([str(mbtrack_cli), "synth", "--out", str(out), "--frames", "40", "--seed", "1"],
                   check=True, capture_output=True)
    return out
