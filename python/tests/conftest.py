"""Shared helpers: the repository's fixtures and the `piano` command line, whose JSON the
tests compare with the package's results (same seeds, same answers)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
FIXTURES = REPO / "fixtures"
# ../shared/benchmarks beside the clone (OMPL.app problems); tests that need it are
# skipped without it, as `cargo test` leaves its data-backed tests ignored.
SHARED = REPO.parent / "shared" / "benchmarks"


def _cli_command() -> list[str]:
    """The `piano` binary: $PIANO_BIN, the debug build `cargo test` leaves, or cargo run."""
    if os.environ.get("PIANO_BIN"):
        return [os.environ["PIANO_BIN"]]
    built = REPO / "target" / "debug" / "piano"
    if built.exists():
        return [str(built)]
    cargo = shutil.which("cargo")
    if cargo is None:
        raise RuntimeError("no piano binary: set PIANO_BIN or build it with cargo build --bin piano")
    return [cargo, "run", "--quiet", "--manifest-path", str(REPO / "Cargo.toml"), "--bin", "piano", "--"]


def run_cli(*args: str) -> dict:
    """Runs `piano ARGS --json` and returns its JSON object."""
    out = subprocess.run(
        [*_cli_command(), *args, "--json"], capture_output=True, text=True, cwd=REPO
    )
    assert out.returncode in (0, 1), f"piano {' '.join(args)} failed: {out.stderr}"
    return json.loads(out.stdout)


@pytest.fixture
def cli():
    return run_cli


def needs_shared(subdir: str):
    """Marks a test that needs ../shared/benchmarks/SUBDIR."""
    return pytest.mark.skipif(
        not (SHARED / subdir).is_dir(), reason=f"needs ../shared/benchmarks/{subdir}"
    )
