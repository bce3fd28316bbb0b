"""Tests of swarmphys.state: the atomic writes every output file goes through."""

from __future__ import annotations

from pathlib import Path

from swarmphys.state import write_atomic

TEXT = '{"format": "swarmphys-state/1"}\n'


def test_an_output_file_goes_into_a_folder_that_already_exists(tmp_path: Path) -> None:
    """Catches the atomic write refusing a folder that is already there (exist_ok dropped): the
    usual case, a state file written into the current folder or a run's output folder."""
    out = write_atomic(tmp_path / "state.json", TEXT)
    assert out.read_text(encoding="utf-8") == TEXT
    again = write_atomic(tmp_path / "state.json", TEXT + "\n")  # a second run, same folder
    assert again.read_text(encoding="utf-8") == TEXT + "\n"


def test_an_output_file_makes_its_missing_folders(tmp_path: Path) -> None:
    """Catches the atomic write making only the last missing folder (parents dropped): a state
    file asked for under runs/2024/a/ where none of those folders exists yet is still written,
    and nothing half-written is left beside it."""
    path = tmp_path / "runs" / "2024" / "a" / "state.json"
    write_atomic(path, TEXT)
    assert path.read_text(encoding="utf-8") == TEXT
    assert sorted(p.name for p in path.parent.iterdir()) == ["state.json"]
