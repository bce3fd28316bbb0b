"""A command whose extra is missing says in one line which extra to install, and exits 2."""

from __future__ import annotations

import pytest

from swarmphys import extras
from swarmphys.cli import main


@pytest.fixture
def no_sweep_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(extras.EXTRAS, "sweep", ("a_module_that_is_not_installed",))
    monkeypatch.setitem(extras.EXTRAS, "maps", ("another_module_that_is_not_installed",))


def test_require_names_the_extra(no_sweep_extra: None) -> None:
    """Mistake caught: a missing optional dependency reported as a bare ImportError traceback."""
    with pytest.raises(extras.MissingExtra, match=r"pip install 'swarmphys\[sweep\]'"):
        extras.require("sweep", "swarmphys sweep")


@pytest.mark.parametrize(
    "argv, extra",
    [
        (["sweep", "--set", "radius=0.2,0.3", "--out", "out"], "sweep"),
        (["import-map", "no-such-map.yaml"], "maps"),
    ],
)
def test_the_cli_says_which_extra_in_one_line(no_sweep_extra: None, capsys, argv, extra) -> None:
    """Mistake caught: `swarmphys sweep` without pandas/Dask failing with an internal error (3)."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"swarmphys[{extra}]" in err


def test_installed_extras_pass() -> None:
    """Mistake caught: `require` refusing an extra whose modules are all there (the test extra
    installs sweep and maps)."""
    extras.require("sweep", "x")
    extras.require("maps", "x")


def test_importing_the_package_or_running_the_cli_brings_no_optional_extra() -> None:
    """Catches an extra's module imported at the package's top (a `TYPE_CHECKING` guard lost,
    an eager import of the sweep): `import swarmphys` and `swarmphys run --help` must work with
    the runtime alone, so neither may load pandas, Dask, pyarrow or matplotlib (nor scikit-image,
    a runtime dependency imported only where a run's end or a map import needs it: it is slow)."""
    import subprocess
    import sys

    code = (
        "import sys, swarmphys, swarmphys.cli.app\n"
        "heavy = ('pandas', 'dask', 'distributed', 'pyarrow', 'matplotlib', 'skimage')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_a_run_that_leaves_space_unreached_needs_no_extra(tmp_path) -> None:
    """Catches the runtime reaching for an extra's module at the end of a run: sim_009 leaves
    unreached regions, whose outlines the figures and pictures need (scikit-image, a runtime
    dependency); with every module of every extra hidden, the run still writes its state."""
    import json
    import subprocess
    import sys

    hidden = sorted({m for mods in extras.EXTRAS.values() for m in mods})
    code = (
        "import sys\n"
        f"for m in {hidden!r}:\n"
        "    sys.modules[m] = None  # import of m fails, as where the extra is not installed\n"
        "from swarmphys.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    state = tmp_path / "sim_009.json"
    run = subprocess.run(
        [sys.executable, "-c", code, "run", "sim_009", "--no-video", "--quiet", "--state", str(state)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode in (0, 1), run.stderr  # 1: below the coverage goal; 3 is a crash
    assert json.loads(state.read_text())["metrics"]["unreached"], "no region unreached: nothing tested"


def test_the_map_readers_of_the_api_name_the_maps_extra(no_sweep_extra: None) -> None:
    """Catches `load_map` / `read_grid` reaching `import yaml` unguarded: a bare
    ModuleNotFoundError where the maps extra is missing."""
    from swarmphys import load_map
    from swarmphys.analysis.grid import read_grid

    for read in (load_map, read_grid):
        with pytest.raises(extras.MissingExtra, match=r"pip install 'swarmphys\[maps\]'"):
            read("maps/gdc-3ne/3ne.yaml")


def test_a_parquet_trajectories_file_is_refused_before_the_run(no_sweep_extra: None, tmp_path) -> None:
    """Catches the Parquet writer's extra checked only after the whole run (its state and
    PNG already written), under the wrong name."""
    import swarmphys

    state = tmp_path / "s.json"
    with pytest.raises(extras.MissingExtra, match=r"Parquet trajectories file needs the 'sweep' extra"):
        swarmphys.run("rect-25x20", state=state, trajectories=tmp_path / "t.parquet")
    assert not state.exists()


def test_a_star_import_needs_no_extra(no_sweep_extra: None) -> None:
    """Catches `sweep` in `__all__`: `from swarmphys import *` then fails where the sweep extra
    is missing."""
    import swarmphys

    names: dict[str, object] = {}
    exec("from swarmphys import *", names)
    assert set(swarmphys.__all__) <= set(names) and "run" in names
