"""Reading and writing demonstrations: CSV (+ ``NAME.truth.json``) and NPZ.

Every writer is atomic: it writes a temporary file beside the target and
renames it into place, so a failure never leaves a partial file behind.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError

__all__ = ["atomic_path", "meta_path", "read_csv_table", "truth_path", "write_csv_table"]

BASE_COLUMNS = ("t", "x", "y", "z", "fx", "fy", "fz")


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


def read_csv_table(path: Path) -> tuple[list[str], NDArray[np.float64]]:
    """The header and the numeric rows of a demonstration CSV.

    Raises :class:`DataError` naming the column and the first bad row for a
    wrong header, a short (truncated) row or a non-numeric cell.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise DataError(f"{path}: not a text CSV file ({e.reason})", str(path)) from None
    lines = text.splitlines()
    if not lines:
        raise DataError(f"{path}: empty file, expected a header {','.join(BASE_COLUMNS)}", str(path))
    header = [h.strip() for h in lines[0].split(",")]
    if tuple(header[:7]) != BASE_COLUMNS:
        want = ",".join(BASE_COLUMNS)
        raise DataError(f"{path}: header must start with {want}, got {lines[0][:80]!r}", "header")
    if len(lines) > 1 and not text.endswith(("\n", "\r")):
        # A cut inside a number still parses: only the missing line end tells.
        raise DataError(
            f"{path}: row {len(lines) - 2} has no line end: truncated? (add a final newline if complete)",
            "row",
            len(lines) - 2,
        )
    rows: list[list[float]] = []
    for r, line in enumerate(lines[1:]):
        if not line.strip():
            continue
        cells = line.split(",")
        if len(cells) != len(header):
            raise DataError(
                f"{path}: row {r} has {len(cells)} values, expected {len(header)} (truncated file?)", "row", r
            )
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            col = next(i for i, c in enumerate(cells) if not _is_float(c))
            cell = cells[col].strip()[:20]
            msg = f"{path}: column {header[col]!r}, row {r}: not a number ({cell!r})"
            raise DataError(msg, header[col], r) from None
    if not rows:
        raise DataError(f"{path}: no data rows", "row")
    return header, np.asarray(rows, dtype=np.float64)


def _is_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True
