"""Shared fixtures of the pytest suite: the repository's fixture files and the `asero`
binary that `cargo test --workspace` builds (ASERO_BIN overrides it), run with --json."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"


def cli_path():
    return pathlib.Path(os.environ.get("ASERO_BIN", ROOT / "target" / "debug" / "asero"))


@pytest.fixture(scope="session")
def cli():
    """Runs the asero binary with the given arguments and returns its stdout (parsed as
    JSON when `json=True`)."""
    binary = cli_path()
    if not binary.exists():
        pytest.fail(f"the asero binary {binary} is missing: run `cargo build -p asero-cli` (or set ASERO_BIN)")

    def run(*args, json_out=True):
        done = subprocess.run(
            [str(binary), "--quiet", *map(str, args)], capture_output=True, text=True, check=False
        )
        assert done.returncode == 0, f"asero {' '.join(map(str, args))} failed:\n{done.stderr}"
        return json.loads(done.stdout) if json_out else done.stdout

    return run


@pytest.fixture(scope="session")
def fixtures():
    return FIXTURES
