"""The recorded demonstration: time, tool-tip positions and forces."""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .columns import resolve_columns
from .errors import DataError
from .fileio import atomic_path, dumps_truth, meta_path, read_csv_table, truth_path, write_csv_table
from .linalg import as_float64
from .plausibility import warn_if_millimetres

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
    def load(
        cls,
        path: str | os.PathLike[str],
        *,
        columns: Mapping[str, str] | str | None = None,
        **bag_options: Any,
    ) -> Demonstration:
        """Read a demonstration: a CSV table (with ``NAME.truth.json`` and
        ``NAME.meta.json`` if present), ``.npz``, or a ROS 2 bag (a directory,
        ``.mcap`` or ``.db3``).

        A CSV's delimiter (``,`` ``;`` tab or whitespace, with a decimal comma
        where the delimiter is not a comma) and its columns are recognised
        from the header (:mod:`segreplay.columns`: ``time``/``t_ms``,
        ``px``/``pos_x``/``x_mm``, ``Fx``/``force_x``/``fx_N``, ...; units are
        converted to SI). Anything but DESIGN.md's own layout is recorded in
        ``meta["source"]`` (delimiter, the column used for each role, units,
        scale factors, ignored columns).

        Parameters
        ----------
        path : path
            The file or bag directory; the format follows from the suffix.
        columns : mapping or str, optional
            CSV only: the column of a role, where the header's names are not
            recognised or are ambiguous: ``{"t": "time", "x": "px:mm"}`` or
            ``"t=time,x=px:mm"`` (``NAME:UNIT`` gives a unit the name lacks).
        **bag_options
            For bags only: ``wrench_topic``, ``pose_topic``, ``wrench_frame``,
            ``tool_frame``, ``base_frame``, ``align``, ``time_source`` (see
            :func:`segreplay.rosbag.load_bag`).

        Warns
        -----
        SegreplayWarning
            The positions span tens of metres or more: millimetres taken for
            metres? (:func:`segreplay.plausibility.warn_if_millimetres`).

        Raises
        ------
        DataError
            Unknown format, a malformed or truncated file (naming the column
            and first bad row), a header whose roles are missing or ambiguous
            (naming the role and the candidates), invalid data, ``columns``
            for a file that is not a CSV, or bag options for a CSV/NPZ.
        OSError
            The file cannot be read.
        """
        source = Path(path)
        suffix = source.suffix.lower()
        if source.is_dir() or suffix in (".mcap", ".db3"):
            from .rosbag import load_bag

            if columns is not None:
                raise DataError("columns: only CSV files take columns=, not ROS 2 bags", "columns")
            demo = load_bag(source, **bag_options)
            warn_if_millimetres(demo, source)
            return demo
        if columns is not None and suffix != ".csv":
            raise DataError(f"columns: only CSV files take columns=, not {suffix or 'this'} files", "columns")
        if bag_options:
            name = next(iter(bag_options))
            raise DataError(f"{name}: only ROS 2 bags take {name}=, not {suffix or 'this'} files", name)
        if suffix == ".csv":
            demo = cls._load_csv(source, columns)
        elif suffix == ".npz":
            demo = cls._load_npz(source)
        else:
            raise DataError(
                f"{source}: unknown demonstration format {suffix!r} (use .csv, .npz or a ROS 2 bag)", "path"
            )
        warn_if_millimetres(demo, source)
        return demo

    @classmethod
    def _load_csv(cls, source: Path, columns: Mapping[str, str] | str | None) -> Demonstration:
        table = read_csv_table(source)
        try:
            layout = resolve_columns(table.header, columns)
        except DataError as e:
            raise DataError(f"{source}: {e}", e.field, e.index) from None
        values = table.values

        def cols(roles: list[str]) -> NDArray[np.float64]:
            out = values[:, [layout.index[r] for r in roles]]
            scale = [layout.scale.get(r, 1.0) for r in roles]
            return out * np.asarray(scale) if any(s != 1.0 for s in scale) else out

        truth = _read_json_beside(truth_path(source), "truth")
        meta = _read_json_beside(meta_path(source), "meta")
        if not layout.default or table.delimiter != "," or table.decimal_comma:
            record = {"format": "csv", "path": str(source), "delimiter": table.delimiter}
            record["decimal"] = "," if table.decimal_comma else "."
            meta.setdefault("source", {**record, **layout.to_dict()})
        q_roles = [f"q{i}" for i in range(1, layout.joints + 1)]
        tau_roles = [f"tau{i}" for i in range(1, layout.torques + 1)]
        return cls(
            t=cols(["t"])[:, 0],
            p=cols(["x", "y", "z"]),
            f=cols(["fx", "fy", "fz"]),
            q=cols(q_roles) if q_roles else None,
            tau=cols(tau_roles) if tau_roles else None,
            truth=truth,
            meta=meta,
        )

    @classmethod
    def _load_npz(cls, source: Path) -> Demonstration:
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
