"""The results table of a sweep: a CSV file that grows one whole row at a time and survives kill -9.

Why CSV and not Parquet: a Parquet file is written whole (its footer comes last), so appending a
row means rewriting the file or keeping one file per row; a CSV line can be appended with one
``write`` on a file opened ``O_APPEND``. A process killed with SIGKILL either made that system
call or did not, so a kill never leaves half a row; a partial last line (a machine crash, a full
disk) is cut off when the table is opened again. A column that appears later (an optional metric
that only some runs produce) is added by rewriting the file to a temporary name and renaming it
over the old one, so the file on disk is always either the old table or the new one. One process,
the sweep's driver, writes the table; no row ever contains a newline.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

__all__ = ["LEADING", "TRAILING", "ResultsTable", "finished_runs", "read_results"]

# Columns in the order a reader expects them (formats.md "Sweep results"); the swept parameters go
# between `visibility` and `seed`, every other metric a run reports after TRAILING.
LEADING = ("radius", "visibility")
TRAILING = (
    "seed",
    "complete",
    "coverage_fraction",
    "robots",
    "deployed",
    "removed",
    "failed",
    "bound",
    "bound_n_mc",
    "bound_area",
    "bound_n_m",
    "ratio",
    "steps",
    "unreachable_area",
    "hexagonality",
    "betti",
    "wall_time_s",
    "error",
    "run_id",
    "worker",
    "video",
)
_CORE = frozenset(TRAILING) - {"unreachable_area", "hexagonality", "betti", "worker", "video"}  # always


def _cell(value: Any) -> str:
    """One value as CSV text: floats exact (repr), lists and tables as JSON, None empty, one line."""
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("" if math.isnan(value) else repr(value))
    if isinstance(value, (list, tuple, dict)):
        value = json.dumps(value, separators=(",", ":"))
    return " ".join(str(value).split()) if isinstance(value, str) else str(value)


def _line(values: Iterable[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(list(values))
    return buf.getvalue()


class ResultsTable:
    """The append-only CSV table of one sweep (see the module docstring for why it is safe)."""

    def __init__(self, path: str | os.PathLike[str], params: Sequence[str]) -> None:
        self.path = Path(path)
        self.params = tuple(params)
        self._order = (*LEADING, *(p for p in self.params if p not in LEADING), *TRAILING)
        self.columns: list[str] = []
        self.rows: list[dict[str, str]] = []  # what the file holds, as text
        self.dropped_tail = 0  # bytes of a partial last line cut off on opening
        self._fd: int | None = None

    # ------------------------------------------------------------------ opening

    def open(self) -> ResultsTable:
        """Create the table with its header, or read an existing one (cutting off a partial row)."""
        if self.path.exists():
            self._repair()
            with self.path.open(newline="", encoding="utf-8") as fh:
                reader = csv.reader(fh)
                self.columns = next(reader, [])
                self.rows = [dict(zip(self.columns, r, strict=True)) for r in reader if r]
            missing = [c for c in (*self.params, *LEADING, *_CORE) if c not in self.columns]
            if missing:
                raise ValueError(f"{self.path}: not the table of this sweep (no column {missing[0]!r})")
        else:
            self.columns = [c for c in self._order if c in _CORE or c in self.params or c in LEADING]
            self._rewrite()
        self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        return self

    def _repair(self) -> None:
        """Cut a partial last line (one that does not end in a newline)."""
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            keep = data.rfind(b"\n") + 1
            self.dropped_tail = len(data) - keep
            with self.path.open("r+b") as fh:
                fh.truncate(keep)

    def _rewrite(self) -> None:
        """Write header and rows to a temporary file and rename it over the table."""
        tmp = self.path.with_name(self.path.name + ".part")
        with tmp.open("w", newline="", encoding="utf-8") as fh:
            fh.write(_line(self.columns))
            for row in self.rows:
                fh.write(_line(row.get(c, "") for c in self.columns))
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, self.path)

    # ------------------------------------------------------------------ rows

    @property
    def run_ids(self) -> list[str]:
        return [r["run_id"] for r in self.rows]

    def append(self, row: Mapping[str, Any]) -> None:
        """Append one finished run (new keys become new columns first, see the module docstring)."""
        if self._fd is None:
            raise ValueError(f"{self.path}: table is not open")
        text = {k: _cell(v) for k, v in row.items()}
        new = [k for k in text if k not in self.columns]
        if new:
            rank = {c: i for i, c in enumerate(self._order)}
            first_seen = {c: len(rank) + i for i, c in enumerate([*self.columns, *new])}
            self.columns = sorted([*self.columns, *new], key=lambda c: rank.get(c, first_seen[c]))
            os.close(self._fd)
            self._fd = None
            self._rewrite()
            self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        data = _line(text.get(c, "") for c in self.columns).encode("utf-8")
        while data:  # one write in practice; a short write is finished, never reordered
            data = data[os.write(self._fd, data) :]
        self.rows.append({c: text.get(c, "") for c in self.columns})

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> ResultsTable:
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()


def finished_runs(path: str | os.PathLike[str]) -> list[str]:
    """The run ids of the whole rows of a table (read only; a partial last line is not a row)."""
    path = Path(path)
    if not path.exists():
        return []
    data = path.read_bytes()
    whole = data[: data.rfind(b"\n") + 1].decode("utf-8")
    rows = list(csv.reader(io.StringIO(whole)))
    if not rows or "run_id" not in rows[0]:
        return []
    k = rows[0].index("run_id")
    return [r[k] for r in rows[1:] if len(r) == len(rows[0])]


def _typed(column: pd.Series) -> pd.Series:
    """A column read as text, typed by what it holds: integers (nullable), booleans (nullable),
    floats, or text. Empty cells (error rows, metrics a run did not produce) are missing values."""
    filled = column[column != ""]
    if filled.empty:
        return column
    if filled.str.fullmatch(r"-?\d+").all():
        return pd.to_numeric(column.replace("", None)).astype("Int64")
    if filled.isin(["True", "False"]).all():
        return column.map({"True": True, "False": False, "": None}).astype("boolean")
    try:
        return pd.to_numeric(column.replace("", None)).astype(float)
    except (ValueError, TypeError):
        return column


def read_results(path: str | os.PathLike[str], text_columns: Iterable[str] = ()) -> pd.DataFrame:
    """The table as a DataFrame with proper types: nullable integers and booleans (empty in error
    rows), floats, and text (`error`, `run_id`, the text parameters given, anything not a number)."""
    keep_text = {"error", "run_id", "worker", "video", *text_columns}
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    for c in df.columns:
        if c not in keep_text:
            df[c] = _typed(df[c])
    return df
