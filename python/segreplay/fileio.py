"""Reading and writing demonstration files: CSV tables (+ ``NAME.truth.json``), atomic writes.

Every writer is atomic: it writes a temporary file beside the target and
renames it into place, so a failure never leaves a partial file behind.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import re
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import _core
from .columns import BASE_ROLES
from .errors import DataError

__all__ = [
    "CsvTable",
    "atomic_path",
    "csv_header",
    "meta_path",
    "read_csv_table",
    "truth_path",
    "write_csv_table",
]


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yields a temporary path beside ``path``; renames it onto ``path`` on success."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp" + target.suffix, dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def truth_path(csv_path: str | os.PathLike[str]) -> Path:
    """``NAME.truth.json`` beside ``NAME.csv``."""
    p = Path(csv_path)
    return p.with_name(p.stem + ".truth.json")


def meta_path(csv_path: str | os.PathLike[str]) -> Path:
    """``NAME.meta.json`` (provenance, preprocessing) beside ``NAME.csv``."""
    p = Path(csv_path)
    return p.with_name(p.stem + ".meta.json")


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_jsonable(v) for v in x]
    return x


def dumps_truth(truth: dict[str, Any]) -> str:
    """Ground truth as JSON text (arrays become lists)."""
    return json.dumps(_jsonable(truth), indent=2, sort_keys=True)


def write_csv_table(path: Path, header: list[str], table: NDArray[np.float64]) -> None:
    """Writes ``table`` with a header line, full float64 precision."""
    np.savetxt(path, table, delimiter=",", header=",".join(header), comments="", fmt="%.17g")


class CsvTable(NamedTuple):
    """The header and numbers of a delimited text table (see :func:`read_csv_table`)."""

    header: list[str]
    values: NDArray[np.float64]
    """(rows, columns) float64."""
    delimiter: str
    """``","``, ``";"``, ``"\\t"`` or ``" "`` (runs of whitespace)."""
    decimal_comma: bool
    """Numbers are written ``0,25``."""


_LINE_ENDS = re.compile(r"\r\n|\r|\n")


def read_csv_table(path: Path) -> CsvTable:
    """The header and the numeric rows of a demonstration table.

    The delimiter (``,`` ``;`` tab or whitespace) and a decimal comma are
    detected. The parse runs in the Rust core (``segreplay::io``); when it
    fails, the rows are scanned again here to name the first bad one.

    Raises :class:`DataError` naming the column and the first bad row for a
    missing header, a short (truncated) row or a non-numeric cell;
    ``OSError`` when the file cannot be read.
    """
    data = path.read_bytes()
    if not data or data.isspace():  # isspace stops at the first other byte; strip() copied the file
        raise DataError(f"{path}: empty file, expected a header {','.join(BASE_ROLES)}", str(path))
    if not data.endswith((b"\n", b"\r")):
        # A cut inside a number still parses: only the missing line end tells.
        rows = _rows(_text(path, data))[1]
        if rows:
            last = len(rows) - 1
            raise DataError(
                f"{path}: row {last} has no line end: truncated? (add a final newline if complete)",
                "row",
                last,
            )
    try:
        header, values, delimiter, decimal_comma = _core.read_csv_table(data)
    except DataError as e:
        _scan(path, data)
        raise DataError(f"{path}: {e}", e.field, e.index) from None
    return CsvTable(header, values, delimiter, decimal_comma)


def csv_header(path: Path) -> list[str]:
    """The column names of a table's header line (its delimiter detected), without reading the rows."""
    with path.open("rb") as fh:
        head = fh.read(1 << 16)
    text = head.decode("utf-8-sig", errors="replace")
    delimiter, _ = _core.csv_dialect(head)
    return [h.strip() for h in _cells(_rows(text)[0], delimiter)]


def _text(path: Path, data: bytes) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise DataError(f"{path}: not a text CSV file ({e.reason})", str(path)) from None


def _rows(text: str) -> tuple[str, list[str]]:
    """The header line and the lines after it (the first line that is not blank is the header)."""
    lines = _LINE_ENDS.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    first = next((i for i, line in enumerate(lines) if line.strip()), len(lines))
    return (lines[first] if first < len(lines) else ""), lines[first + 1 :]


def _scan(path: Path, data: bytes) -> None:
    """Raises the :class:`DataError` naming the first bad row of a table the fast parser refused.

    Returns without raising when the scan finds no bad row (a number only
    Python reads, such as ``1_000``); the caller then reports the parser's
    own error.
    """
    text = _text(path, data)
    delimiter, decimal_comma = _core.csv_dialect(data)
    header_line, lines = _rows(text)
    header = [h.strip() for h in _cells(header_line, delimiter)]
    while header and not header[-1]:
        header.pop()
    k = len(header)
    for r, line in enumerate(lines):
        if not line.strip():
            continue
        cells = _cells(line, delimiter)
        while len(cells) > k and not cells[-1].strip():
            cells.pop()
        if len(cells) != k:
            raise DataError(
                f"{path}: row {r} has {len(cells)} values, expected {k} (truncated file?)", "row", r
            )
        for col, cell in enumerate(cells):
            if not _is_float(cell, decimal_comma):
                shown = cell.strip()[:20]
                msg = f"{path}: column {header[col]!r}, row {r}: not a number ({shown!r})"
                raise DataError(msg, header[col], r)


def _cells(line: str, delimiter: str) -> list[str]:
    if delimiter == " ":
        return [c for c in re.split(r"[ \t]+", line) if c]
    try:
        return next(csv.reader([line], delimiter=delimiter), [])
    except csv.Error:
        return line.split(delimiter)


def _is_float(s: str, decimal_comma: bool = False) -> bool:
    try:
        float(s.replace(",", ".") if decimal_comma else s)
    except ValueError:
        return False
    return True
