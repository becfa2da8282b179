"""The recorded demonstration: time, tool-tip positions and forces."""

from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import DataError
from .fileio import atomic_path, dumps_truth, meta_path, read_csv_table, truth_path, write_csv_table
from .linalg import as_float64

__all__ = ["Demonstration", "check_rows", "check_time"]


def check_rows(
    x: ArrayLike, name: str, n: int | None, cols: int | None, *, finite: bool = True
) -> NDArray[np.float64]:
    """``x`` as a finite float64 array of shape ``(n, cols)`` (``None`` = any),
    or a :class:`DataError` naming ``name`` and the first bad row.

    ``finite=False`` leaves the finite check to a core call that makes it
    anyway (and names the same row), saving a pass over the data."""
    arr = as_float64(x, name)
    want = f"({'N' if n is None else n},{'k' if cols is None else cols})"
    if arr.ndim != 2 or (n is not None and arr.shape[0] != n) or (cols is not None and arr.shape[1] != cols):
        raise DataError(f"{name}: expected {want} float64, got {arr.shape}", name)
    bad = ~np.isfinite(arr) if finite else None
    if bad is not None and bad.any():
        row = int(np.argmax(bad.any(axis=1)))
        raise DataError(f"{name}: non-finite value at row {row}", name, row)
    return np.ascontiguousarray(arr)


def check_time(t: ArrayLike) -> NDArray[np.float64]:
    """``t`` as a finite, strictly increasing (N,) float64 array."""
    arr = as_float64(t, "t")
    if arr.ndim != 1:
        raise DataError(f"t: expected (N,) float64, got {arr.shape}", "t")
    bad = ~np.isfinite(arr)
    if bad.any():
        i = int(np.argmax(bad))
        raise DataError(f"t: non-finite value at index {i}", "t", i)
    steps = np.diff(arr)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise DataError(
            f"t: not strictly increasing at index {i} (t[{i}] = {arr[i]!r} <= t[{i - 1}] = {arr[i - 1]!r})",
            "t",
            i,
        )
    return np.ascontiguousarray(arr)


@dataclass(frozen=True, eq=False)
class Demonstration:
    """One demonstration of a contact task (DESIGN.md conventions).

    Parameters
    ----------
    t : (N,) array
        Time, s, strictly increasing.
    p : (N, 3) array
        Tool-tip position in the base frame, m.
    f : (N, 3) array
        Force the tool exerts **on the environment**, base frame, N (pressing
        down on a table gives ``fz < 0``).
    q, tau : (N, n) arrays, optional
        Joint angles (rad) and measured joint torques (N·m).
    truth : dict
        Ground truth when known (simulated scenes): ``contact_intervals``,
        ``surface_normal``, ...
    meta : dict
        JSON-able provenance: ``meta["source"]`` (where a bag's data came
        from), ``meta["preprocessing"]`` (what :func:`segreplay.preprocess`
        did). Saved beside a CSV as ``NAME.meta.json``, inside an NPZ.

    Raises
    ------
    DataError
        A field with the wrong shape, a NaN, or non-increasing time.
    """

    t: NDArray[np.float64]
    p: NDArray[np.float64]
    f: NDArray[np.float64]
    q: NDArray[np.float64] | None = None
    tau: NDArray[np.float64] | None = None
    truth: dict[str, Any] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = check_time(self.t)
        n = len(t)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "p", check_rows(self.p, "p", n, 3))
        object.__setattr__(self, "f", check_rows(self.f, "f", n, 3))
        if self.q is not None:
            object.__setattr__(self, "q", check_rows(self.q, "q", n, None))
        if self.tau is not None:
            ncols = None if self.q is None else self.q.shape[1]
            object.__setattr__(self, "tau", check_rows(self.tau, "tau", n, ncols))
        object.__setattr__(self, "truth", dict(self.truth))
        object.__setattr__(self, "meta", dict(self.meta))

    def __len__(self) -> int:
        return len(self.t)

    @property
    def rate(self) -> float:
        """Median sample rate, Hz."""
        return float(1.0 / np.median(np.diff(self.t))) if len(self.t) > 1 else float("nan")

    # ------------------------------------------------------------------ files

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write to ``.csv`` (ground truth beside it as ``NAME.truth.json``) or ``.npz``.

        CSV columns: ``t,x,y,z,fx,fy,fz`` then ``q1..qn``, ``tau1..taun``
        when present. The write is atomic: on error nothing is left behind.
        """
        target = Path(path)
        suffix = target.suffix.lower()
        if suffix == ".csv":
            header = ["t", "x", "y", "z", "fx", "fy", "fz"]
            cols = [self.t[:, None], self.p, self.f]
            if self.q is not None:
                header += [f"q{i + 1}" for i in range(self.q.shape[1])]
                cols.append(self.q)
            if self.tau is not None:
                header += [f"tau{i + 1}" for i in range(self.tau.shape[1])]
                cols.append(self.tau)
            table = np.hstack(cols)
            truth_text = dumps_truth(self.truth) if self.truth else None
            meta_text = dumps_truth(self.meta) if self.meta else None
            with atomic_path(target) as tmp:
                write_csv_table(tmp, header, table)
                if truth_text is not None:
                    with atomic_path(truth_path(target)) as tmp_truth:
                        tmp_truth.write_text(truth_text, encoding="utf-8")
                if meta_text is not None:
                    with atomic_path(meta_path(target)) as tmp_meta:
                        tmp_meta.write_text(meta_text, encoding="utf-8")
        elif suffix == ".npz":
            arrays: dict[str, Any] = {"t": self.t, "p": self.p, "f": self.f}
            arrays["truth"] = np.asarray(dumps_truth(self.truth))
            if self.meta:
                arrays["meta"] = np.asarray(dumps_truth(self.meta))
            if self.q is not None:
                arrays["q"] = self.q
            if self.tau is not None:
                arrays["tau"] = self.tau
            with atomic_path(target) as tmp, open(tmp, "wb") as fh:
                np.savez(fh, **arrays)
        else:
            raise DataError(f"{target}: unknown demonstration format {suffix!r} (use .csv or .npz)", "path")

    @classmethod
    def load(cls, path: str | os.PathLike[str], **bag_options: Any) -> Demonstration:
        """Read a demonstration: ``.csv`` (with ``NAME.truth.json`` and ``NAME.meta.json``
        if present), ``.npz``, or a ROS 2 bag (a directory, ``.mcap`` or ``.db3``).

        Parameters
        ----------
        path : path
            The file or bag directory; the format follows from the suffix.
        **bag_options
            For bags only: ``wrench_topic``, ``pose_topic``, ``wrench_frame``,
            ``tool_frame``, ``base_frame``, ``align``, ``time_source`` (see
            :func:`segreplay.rosbag.load_bag`).

        Raises
        ------
        DataError
            Unknown format, a malformed or truncated file (naming the column
            and first bad row), invalid data, or bag options for a CSV/NPZ.
        OSError
            The file cannot be read.
        """
        source = Path(path)
        suffix = source.suffix.lower()
        if source.is_dir() or suffix in (".mcap", ".db3"):
            from .rosbag import load_bag

            return load_bag(source, **bag_options)
        if bag_options:
            name = next(iter(bag_options))
            raise DataError(f"{name}: only ROS 2 bags take {name}=, not {suffix or 'this'} files", name)
        if suffix == ".csv":
            header, table = read_csv_table(source)
            qcols = [i for i, h in enumerate(header) if h.startswith("q")]
            tcols = [i for i, h in enumerate(header) if h.startswith("tau")]
            known = set(range(7)) | set(qcols) | set(tcols)
            extra = [header[i] for i in range(len(header)) if i not in known]
            if extra:
                raise DataError(f"{source}: unknown column {extra[0]!r}", extra[0])
            truth = _read_json_beside(truth_path(source), "truth")
            meta = _read_json_beside(meta_path(source), "meta")
            return cls(
                t=table[:, 0],
                p=table[:, 1:4],
                f=table[:, 4:7],
                q=table[:, qcols] if qcols else None,
                tau=table[:, tcols] if tcols else None,
                truth=truth,
                meta=meta,
            )
        if suffix == ".npz":
            try:
                with np.load(source, allow_pickle=False) as z:
                    missing = [k for k in ("t", "p", "f") if k not in z.files]
                    if missing:
                        raise DataError(f"{source}: missing array {missing[0]!r}", missing[0])
                    truth = json.loads(str(z["truth"])) if "truth" in z.files else {}
                    meta = json.loads(str(z["meta"])) if "meta" in z.files else {}
                    return cls(
                        t=z["t"],
                        p=z["p"],
                        f=z["f"],
                        q=z["q"] if "q" in z.files else None,
                        tau=z["tau"] if "tau" in z.files else None,
                        truth=truth,
                        meta=meta,
                    )
            except (zipfile.BadZipFile, EOFError, ValueError) as e:
                if isinstance(e, DataError):
                    raise
                raise DataError(f"{source}: not a readable .npz file ({e})", "path") from None
        raise DataError(
            f"{source}: unknown demonstration format {suffix!r} (use .csv, .npz or a ROS 2 bag)", "path"
        )


def _read_json_beside(path: Path, field: str) -> dict[str, Any]:
    """The JSON object in ``path`` ({} when there is no such file)."""
    if not path.exists():
        return {}
    try:
        value = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: not valid JSON ({e.msg} at line {e.lineno})", field) from None
    if not isinstance(value, dict):
        raise DataError(f"{path}: expected a JSON object, got {type(value).__name__}", field)
    return value
