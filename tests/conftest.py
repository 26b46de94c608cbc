"""Shared fixtures: the repository's paths, the command line run in-process (and, for a few
smoke tests, as a real process), the shipped presets loaded once, files written or copied
into a test's own folder; and the cold-cache warm-up of the compiled dynamics kernel.

The kernel warm-up. numba compiles the simulation kernel on its first use, once per checkout
(~40 s of CPU), then loads it from its cache. A session whose selection holds both tests that
simulate (marked ``kernel``: a module's ``pytestmark`` or the test's decorator) and tests that
do not starts that compilation in a separate process at once, runs the unmarked tests first
(on the other core, meanwhile) and the marked ones after the process has written the cache;
tests keep their order inside each group. An unmarked test that simulates is still right,
only slower: it compiles for itself. ``PLANTRAIN_TEST_WARMUP=0`` turns the warm-up (not the
order) off; with pytest-xdist's workers it is off too (they are the parallel processes).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
PRESETS = ROOT / "plantrain" / "config" / "presets"
DATA = ROOT / "tests" / "data"

# --------------------------------------------------------------------------- paths


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The checkout's root folder (README.md, configs/, plantrain/)."""
    return ROOT


@pytest.fixture(scope="session")
def configs_dir() -> Path:
    """configs/: the shipped example transmissions and scenarios."""
    return CONFIGS


@pytest.fixture(scope="session")
def presets_dir() -> Path:
    """plantrain/config/presets/: the preset files shipped inside the package."""
    return PRESETS


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """tests/data/: good/, bad/ (the refusal corpus) and warn/ (the warning corpus)."""
    return DATA


# --------------------------------------------------------------------------- the command line


@dataclass(frozen=True)
class CliResult:
    """What one ``plantrain`` command gave: its exit code and everything it printed."""

    code: int
    out: str
    err: str

    def json(self) -> Any:
        """stdout parsed as JSON (a failing command's stderr in the assertion message)."""
        assert self.code == 0, self.err
        return json.loads(self.out)


CliRunner = Callable[..., CliResult]


def _exit_code(exc: SystemExit) -> int:
    code = exc.code
    if code is None:
        return 0
    return code if isinstance(code, int) else 1


@pytest.fixture
def cli(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> CliRunner:
    """``cli(*args, cwd=None) -> CliResult``: ``plantrain ARGS`` run in this process through
    ``plantrain.output.cli.main``, as the console script runs it (argparse's own exits, 2 for a
    bad argument, included), with ``PLANTRAIN_DEBUG`` unset and from ``cwd`` when given.
    Arguments may be paths or numbers."""
    from plantrain.output.cli import main

    monkeypatch.delenv("PLANTRAIN_DEBUG", raising=False)

    def run(*args: object, cwd: Path | str | None = None) -> CliResult:
        capsys.readouterr()  # what the test printed before is not the command's
        with monkeypatch.context() as m:
            if cwd is not None:
                m.chdir(cwd)
            try:
                code = main([str(a) for a in args])
            except SystemExit as exc:
                code = _exit_code(exc)
        out, err = capsys.readouterr()
        return CliResult(code, out, err)

    return run


def _commands() -> tuple[str, ...]:
    from plantrain.output.cli import build_parser

    parser = build_parser()
    for action in parser._actions:  # argparse keeps its sub-commands on a private action
        if action.choices and isinstance(action.choices, dict):
            return tuple(action.choices)
    return ()


@pytest.fixture(scope="session")
def gear_command() -> str:
    """The name of the gear-table command: ``gears`` where the CLI has it, else the older
    ``modes`` (kept as its alias)."""
    return "gears" if "gears" in _commands() else "modes"


@pytest.fixture(scope="session")
def cli_commands() -> tuple[str, ...]:
    """Every sub-command name (aliases included) the CLI accepts."""
    return _commands()


@pytest.fixture
def plantrain_process() -> CliRunner:
    """``plantrain_process(*args, cwd=None, module=True) -> CliResult``: a real process, for
    the few tests of what only a process shows (the interpreter starts, the exit status, no
    traceback): ``python -m plantrain`` or, with ``module=False``, the console script."""

    def run(*args: object, cwd: Path | str | None = None, module: bool = True) -> CliResult:
        env = {k: v for k, v in os.environ.items() if k != "PLANTRAIN_DEBUG"}
        if module:
            command = [sys.executable, "-m", "plantrain"]
        else:
            script = shutil.which("plantrain", path=str(Path(sys.executable).parent))
            command = [script or "plantrain"]
        done = subprocess.run(
            [*command, *map(str, args)],
            capture_output=True,
            text=True,
            cwd=cwd,
            env=env,
            timeout=300,
        )
        return CliResult(done.returncode, done.stdout, done.stderr)

    return run


# --------------------------------------------------------------------------- loaded presets


@pytest.fixture(scope="session")
def presets() -> dict[str, Any]:
    """Every shipped preset, loaded once: name → ``plantrain.Drivetrain`` (immutable)."""
    import plantrain as pt
    from plantrain.config import presets as shipped

    return {name: pt.load(name) for name in shipped.available()}


@pytest.fixture(scope="session")
def ev_mst(presets: dict[str, Any]) -> Any:
    """The paper's EV multi-speed transmission, loaded once."""
    return presets["ev-mst"]


# --------------------------------------------------------------------------- files


@pytest.fixture
def write_yaml(tmp_path: Path) -> Callable[..., Path]:
    """``write_yaml(data, name="train.yaml") -> Path``: ``data`` (a dict, or YAML text) as a
    file of the test's own folder."""

    def write(data: dict[str, Any] | str, name: str = "train.yaml") -> Path:
        path = tmp_path / name
        text = data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False)
        path.write_text(text, encoding="utf-8")
        return path

    return write


@pytest.fixture
def write_scenario(write_yaml: Callable[..., Path]) -> Callable[..., Path]:
    """``write_scenario(transmission, scenario) -> Path``: train.yaml and a scenario.yaml
    naming it (title "test" unless given) in the test's own folder; returns the scenario."""

    def write(transmission: dict[str, Any], scenario: dict[str, Any]) -> Path:
        write_yaml(transmission, "train.yaml")
        return write_yaml(
            {"title": "test", "transmission": "train.yaml", **scenario}, "scenario.yaml"
        )

    return write


@pytest.fixture
def copy_data(tmp_path: Path) -> Callable[..., Path]:
    """``copy_data(*names) -> Path``: the files ``tests/data/<name>`` (e.g. ``"good/minimal.yaml"``)
    copied side by side into the test's own folder, which is returned: a command that wrongly
    writes harms only the copies."""

    def copy(*names: str) -> Path:
        for name in names:
            shutil.copy(DATA / name, tmp_path / Path(name).name)
        return tmp_path

    return copy


# --------------------------------------------------------------------------- kernel warm-up

_WARMUP_SCENARIO = DATA / "good" / "scenario.yaml"
_LATE = pytest.StashKey[frozenset[str]]()
_warmup: subprocess.Popen[bytes] | None = None


def _simulates(item: pytest.Item) -> bool:
    return item.get_closest_marker("kernel") is not None


@pytest.hookimpl(trylast=True)  # after -k / -m have deselected
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The tests that simulate after the others; the warm-up started when both are
    selected."""
    global _warmup
    late = [item for item in items if _simulates(item)]
    if not late or len(late) == len(items):
        return
    ids = {item.nodeid for item in late}
    items[:] = [item for item in items if item.nodeid not in ids] + late
    config.stash[_LATE] = frozenset(ids)
    wanted = os.environ.get("PLANTRAIN_TEST_WARMUP", "1") != "0"
    if wanted and _warmup is None and "PYTEST_XDIST_WORKER" not in os.environ:
        _warmup = subprocess.Popen(
            [sys.executable, "-m", "plantrain", "simulate", str(_WARMUP_SCENARIO), "--quiet"],
            cwd=ROOT,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )


def _finish_warmup(timeout: float) -> None:
    """Wait for the warm-up process (at most ``timeout`` s, then end it)."""
    global _warmup
    if _warmup is None:
        return
    try:
        _warmup.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        _warmup.kill()
        _warmup.wait()
    _warmup = None


def pytest_runtest_setup(item: pytest.Item) -> None:
    """A simulating test waits until the warm-up has written the kernel's cache."""
    if _warmup is not None and item.nodeid in item.config.stash.get(_LATE, ()):
        _finish_warmup(timeout=600)


def pytest_unconfigure(config: pytest.Config) -> None:
    _finish_warmup(timeout=0)
