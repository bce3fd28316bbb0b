"""The static checks catch mistakes: the project's own ruff and mypy configuration, and
scripts/test.sh, fail on a deliberately broken file (and pass on a clean one).

Each test copies pyproject.toml (and, for the last one, scripts/) into a temporary folder
beside a few small files with known mistakes, so a configuration that stops catching them
fails the suite. They run the project's pinned tools from .venv.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# One file per mistake, each with the rule code the configuration must report for it.
RUFF_MISTAKES = {
    "F401": "import os\n",  # an unused import (pyflakes)
    "F841": "def f() -> None:\n    x = 1\n",  # a local assigned and never used
    "E711": "def f(x: int | None) -> bool:\n    return x == None\n",  # pycodestyle
    "E501": f"X = {'1' * 107}\n",  # 111 characters: one over the line length of 110
    "B006": "def f(x: list[int] = []) -> list[int]:\n    return x\n",  # bugbear: mutable default
    "B023": (  # bugbear: a closure over a loop variable
        "def f() -> list:\n"
        "    out = []\n"
        "    for i in range(3):\n"
        "        out.append(lambda: i)\n"
        "    return out\n"
    ),
    "UP006": "import typing\n\n\ndef f(x: typing.List[int]) -> int:\n    return len(x)\n",  # pyupgrade
    "I001": "import sys\nimport os\n\nprint(os, sys)\n",  # isort: unsorted imports
    "SIM108": (  # simplify: an if/else that is a conditional expression
        "def f(c: bool) -> int:\n    if c:\n        x = 1\n    else:\n        x = 2\n    return x\n"
    ),
    "RUF005": "def f(a: list[int]) -> list[int]:\n    return a + [1]\n",  # RUF: unpack, not +
}

# Files with type mistakes (ruff-clean) and the mypy error code each must give.
MYPY_MISTAKES = {
    "return-value": "def f(x: int) -> str:\n    return x\n",  # a wrong type
    "no-untyped-def": "def f(x):\n    return x\n",  # disallow_untyped_defs
    "operator": "def f(x: float | None) -> float:\n    return 1.0 / x\n",  # None reaching a division
    "arg-type": "def f(x: int) -> int:\n    return x\n\n\nf('one')\n",
}

CLEAN = (
    '"""A clean module: every check passes on it."""\n\n'
    "import imageio_ffmpeg  # no stubs: ignored by name in pyproject.toml\n\n"
    f"LONG = {'1' * 103}\n\n\n"  # 110 characters: exactly the line length
    "def double(x: int) -> int:\n"
    "    return 2 * x + len(imageio_ffmpeg.__name__) * 0\n"
)


def _run(args: list[str], cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, env=env, timeout=100)


def _project(tmp: Path, files: dict[str, str]) -> Path:
    """A folder with the project's pyproject.toml and a package `swarmphys` holding `files`."""
    shutil.copy2(ROOT / "pyproject.toml", tmp / "pyproject.toml")  # copy2 keeps the mtime
    pkg = tmp / "swarmphys"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for name, text in files.items():
        (pkg / f"{name}.py").write_text(text)
    return tmp


def _stem(code: str) -> str:
    return "m_" + code.lower().replace("-", "_")


def test_ruff_reports_each_rule_family(tmp_path: Path) -> None:
    proj = _project(tmp_path, {_stem(c): text for c, text in RUFF_MISTAKES.items()} | {"clean": CLEAN})
    proc = _run([sys.executable, "-m", "ruff", "check", "--output-format", "concise", "swarmphys"], proj)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    found: dict[str, set[str]] = {}
    for line in proc.stdout.splitlines():
        if line.startswith("swarmphys/"):
            path, _, rest = line.partition(": ")
            found.setdefault(Path(path.split(":")[0]).stem, set()).add(rest.split()[0])
    assert {c: found.get(_stem(c), set()) for c in RUFF_MISTAKES} == {c: {c} for c in RUFF_MISTAKES}
    assert "clean" not in found  # the 110-character line and the ignored import pass


def test_ruff_format_check_fails_on_unformatted_code(tmp_path: Path) -> None:
    proj = _project(tmp_path, {"ugly": "x = { 'a':1 }\n", "clean": CLEAN})
    proc = _run([sys.executable, "-m", "ruff", "format", "--check", "swarmphys"], proj)
    assert proc.returncode == 1
    assert "--> swarmphys/ugly.py" in proc.stdout
    assert "1 file would be reformatted, 2 files already formatted" in proc.stdout


@pytest.mark.slow
def test_mypy_reports_wrong_types_and_untyped_defs(tmp_path: Path) -> None:
    files = {_stem(c): text for c, text in MYPY_MISTAKES.items()} | {"clean": CLEAN}
    proj = _project(tmp_path, files)
    proc = _run([sys.executable, "-m", "mypy"], proj)  # the files and flags of pyproject.toml
    assert proc.returncode == 1, proc.stdout + proc.stderr
    found: dict[str, set[str]] = {}
    for line in proc.stdout.splitlines():
        if line.startswith("swarmphys/") and ": error: " in line and line.endswith("]"):
            found.setdefault(Path(line.split(":")[0]).stem, set()).add(line.rsplit("[", 1)[1][:-1])
    assert {c: found.get(_stem(c), set()) for c in MYPY_MISTAKES} == {c: {c} for c in MYPY_MISTAKES}
    assert "clean" not in found


def test_pre_commit_config_is_valid() -> None:
    proc = _run([sys.executable, "-m", "pre_commit", "validate-config", ".pre-commit-config.yaml"], ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.slow
@pytest.mark.parametrize(
    "broken, stage",
    [
        ({"bad": "import os\n"}, "ruff check"),  # an unused import
        ({"bad": "x = { 'a':1 }\n"}, "ruff format --check"),
        ({"bad": "def f(x: int) -> str:\n    return x\n"}, "mypy"),  # a wrong type
        ({}, None),  # clean: every stage passes and pytest runs
    ],
    ids=["unused-import", "unformatted", "wrong-type", "clean"],
)
def test_test_command_fails_on_a_broken_file(
    tmp_path: Path, broken: dict[str, str], stage: str | None
) -> None:
    """scripts/test.sh, copied beside a tiny package, stops at the stage that finds the mistake
    and never reaches pytest; on a clean package it runs pytest."""
    venv = ROOT / ".venv"
    stamp = venv / ".swarmphys-installed-test-dev"  # the stamp of the extras scripts/test.sh installs
    assert stamp.is_file(), "run the suite through scripts/test.sh (it sets up .venv)"
    proj = _project(tmp_path, {"clean": CLEAN, **broken})
    # the copied pyproject must not look newer than the install stamp, or setup.sh would reinstall
    t = stamp.stat().st_mtime - 60
    os.utime(proj / "pyproject.toml", (t, t))
    shutil.copytree(ROOT / "scripts", proj / "scripts")
    (proj / ".venv").symlink_to(venv)
    for folder in ("benchmarks",):
        (proj / folder).mkdir()
    (proj / "tests").mkdir()
    (proj / "tests" / "test_ok.py").write_text(
        "from swarmphys.clean import double\n\n\ndef test_double() -> None:\n    assert double(2) == 4\n"
    )
    proc = _run(["bash", str(proj / "scripts" / "test.sh"), "-q", "-p", "no:cacheprovider"], proj)
    stages = [line[3:] for line in proc.stderr.splitlines() if line.startswith("== ")]
    if stage is None:
        assert proc.returncode == 0, proc.stdout + proc.stderr
        assert stages == ["ruff check", "ruff format --check", "mypy", "pytest"]
        assert "1 passed" in proc.stdout
    else:
        assert proc.returncode != 0
        assert stages[-1] == stage, proc.stderr  # it stopped at the stage that found the mistake
        assert "pytest" not in stages


LEAKY_TESTS = """
import os, random
from pathlib import Path

import numpy as np


def test_env():
    os.environ["SWARMPHYS_LEAK"] = "1"


def test_numpy_global():
    np.random.seed(3)


def test_random_global():
    random.random()


def test_file_in_repository():
    Path("leak.txt").write_text("x")


def test_clean(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SWARMPHYS_FINE", "1")
    np.random.default_rng(0).random()
    (tmp_path / "fine.txt").write_text("x")


def test_chdir(tmp_path):  # last: the folders of the others are the repository's
    os.chdir(tmp_path)
"""


@pytest.mark.slow
def test_leak_guard_fails_tests_that_leak_state(tmp_path: Path) -> None:
    """tests/conftest.py fails each test that changes cwd, env, a global RNG or the repository."""
    (tmp_path / "tests").mkdir()
    shutil.copy(ROOT / "tests" / "conftest.py", tmp_path / "tests" / "conftest.py")
    (tmp_path / "tests" / "test_leaky.py").write_text(LEAKY_TESTS)
    env = dict(os.environ, COLUMNS="1000")  # summary lines in full
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rE", "tests"]
    proc = _run(cmd, tmp_path, env)
    errors = {
        line.split("::")[1].split()[0]: line
        for line in proc.stdout.splitlines()
        if line.startswith("ERROR tests/test_leaky.py::")
    }
    assert sorted(errors) == [
        "test_chdir",
        "test_env",
        "test_file_in_repository",
        "test_numpy_global",
        "test_random_global",
    ], proc.stdout
    assert "6 passed, 5 errors" in proc.stdout
    assert "working directory changed" in errors["test_chdir"]
    assert "SWARMPHYS_LEAK" in errors["test_env"]
    assert "leak.txt" in errors["test_file_in_repository"]


def test_every_benchmark_imports_when_run_as_its_docstring_says() -> None:
    """Catches a benchmark that imports the tests' floors but only runs with the repository root
    on sys.path: `python benchmarks/x.py` puts benchmarks/ first, not the root, so each script
    must find `tests` itself. Every script's top level runs from another folder, as a user would."""
    scripts = sorted(str(p) for p in (ROOT / "benchmarks").glob("*.py") if not p.name.startswith("_"))
    probe = (
        "import runpy, sys\n"
        "for f in sys.argv[1:]:\n"
        "    sys.path[0] = f.rsplit('/', 1)[0]\n"
        "    runpy.run_path(f, run_name='benchmark_probe')\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run(
        [sys.executable, "-c", probe, *scripts],
        cwd=tempfile.gettempdir(),
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert len(scripts) >= 15  # the probe saw the benchmarks, not an empty folder
