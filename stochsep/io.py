"""NetCDF input and output: clean errors on bad files, atomic writes (temp file + rename).

Files are written CF-1.10 clean at the structural level (:func:`write_netcdf`); the producer of a
Dataset still owns its content attributes (``units``, ``long_name`` of data variables,
``Conventions`` and provenance).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from stochsep.errors import InputError

__all__ = ["atomic_path", "cf_layout", "current_umask", "open_dataset", "write_netcdf"]

_MAGIC = (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")


def open_dataset(path: str | os.PathLike[str], *, what: str = "input") -> xr.Dataset:
    """Open a NetCDF file fully into memory.

    Raises
    ------
    InputError
        If the file is missing or is not NetCDF; the message names ``what`` and the path.
    """
    p = Path(path)
    if not p.exists():
        raise InputError(f"{what} file '{p}': does not exist")
    try:
        with p.open("rb") as fh:
            head = fh.read(8)
    except OSError as exc:
        raise InputError(f"{what} file '{p}': cannot be read ({exc.strerror})") from None
    if not any(head.startswith(m) for m in _MAGIC):
        raise InputError(f"{what} file '{p}': not a NetCDF file")
    try:
        with xr.open_dataset(p) as ds:
            return _decode_labels(ds.load())
    except Exception as exc:  # any decoder failure is a bad input file
        raise InputError(
            f"{what} file '{p}': not a readable NetCDF file ({type(exc).__name__})"
        ) from None


def current_umask() -> int:
    """The process umask, read without changing it where the platform allows.

    Linux reports it in ``/proc/self/status`` (kernel 4.7+), which is thread-safe. Elsewhere it
    is read by ``os.umask(0)`` and restored at once: a file another thread creates in that
    instant would get mode 0666/0777. It is read per call (not once at import) so a umask set
    after import, by the program or by a test, is honoured.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path in the target's folder; rename it onto ``path`` on success.

    Nothing is left behind on failure, and readers never see a partial file. Temporary files
    of an earlier writer of the same target that was killed (SIGKILL, power loss) are removed.
    The file gets the mode a plain ``open(path, "w")`` would give a new file, 0o666 & ~umask
    (``tempfile.mkstemp`` creates it 0o600, readable by its owner only).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    for stale in target.parent.glob(f".{target.name}.*.part"):  # left by a killed writer
        stale.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # after the writer, which may have re-created the file with its own mode
        os.chmod(tmp_path, 0o666 & ~current_umask())
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


#: Attribute that marks the auxiliary label variable written for a string dimension coordinate.
LABELS_OF = "stochsep_labels_of"


def _is_string(var: xr.Variable | xr.DataArray) -> bool:
    return var.dtype.kind in "USO"


def cf_layout(ds: xr.Dataset) -> tuple[xr.Dataset, dict[str, dict[str, Any]]]:
    """The Dataset as :func:`write_netcdf` stores it, and the per-variable encoding.

    Structural CF-1.10 rules applied here, so that no producer has to remember them:

    * A coordinate variable (1-D, named like its dimension) must be numeric (CF §1.3, §5). A
      string dimension coordinate such as ``store`` or ``output`` is stored as the auxiliary
      label variable ``<dim>_label`` (CF §6.1, referenced by the data variables' ``coordinates``
      attribute) with the dimension left without a coordinate variable; :func:`open_dataset`
      turns it back into the dimension coordinate, so the round trip is transparent.
    * Coordinate variables and the boundary variables named by their ``bounds`` attribute carry
      no ``_FillValue`` (CF §2.5.1, §7.1); neither does any floating-point variable without NaN
      (xarray would otherwise add ``_FillValue = NaN`` to every float).
    * A dimension coordinate with neither ``long_name`` nor ``standard_name`` gets a generic
      ``long_name`` (CF §3.3 recommends one on every variable): ``"<dim> index"`` for integers,
      else the dimension's name. An existing ``long_name`` is never changed.
    * Numeric data variables are compressed (zlib level 1).
    """
    ds = ds.copy(deep=False)
    for dim in list(ds.dims):
        if dim in ds.coords and ds[dim].ndim == 1 and _is_string(ds[dim]):
            label = f"{dim}_label"
            if label in ds.variables:
                raise ValueError(
                    f"write_netcdf: cannot store string coordinate {dim!r}: {label!r} exists"
                )
            var = ds[dim].variable.to_base_variable()
            values = np.asarray(var.values).astype(str)
            attrs = dict(var.attrs) | {LABELS_OF: str(dim)}
            attrs.setdefault("long_name", f"{dim} name")
            ds = ds.drop_vars([dim]).assign_coords({label: ((dim,), values.astype(object), attrs)})
    bounds = {str(ds[c].attrs["bounds"]) for c in ds.variables if "bounds" in ds[c].attrs} & {
        str(v) for v in ds.variables
    }
    enc: dict[str, dict[str, Any]] = {}
    for name in ds.variables:
        arr = ds[name]
        e: dict[str, Any] = {}
        is_coord_var = name in ds.dims and arr.ndim == 1
        if is_coord_var and not ({"long_name", "standard_name"} & set(arr.attrs)):
            generic = f"{name} index" if arr.dtype.kind in "iu" else str(name).replace("_", " ")
            ds[name].attrs["long_name"] = generic
        if arr.dtype.kind == "f":
            no_nan = not bool(np.isnan(arr.values).any())
            if is_coord_var or name in bounds or no_nan:
                e["_FillValue"] = None
        if name in ds.data_vars and arr.dtype.kind in "fiub" and arr.ndim > 0:
            e.update(zlib=True, complevel=1)
        if e:
            enc[str(name)] = e
    return ds, enc


def _decode_labels(ds: xr.Dataset) -> xr.Dataset:
    """Undo the string-coordinate encoding of :func:`cf_layout`."""
    for name in list(ds.variables):
        dim = ds[name].attrs.get(LABELS_OF)
        if dim is None or ds[name].dims != (dim,):
            continue
        attrs = {k: v for k, v in ds[name].attrs.items() if k != LABELS_OF}
        values = np.asarray(ds[name].values).astype(str)
        ds = ds.drop_vars([name]).assign_coords({dim: ((dim,), values, attrs)})
    return ds


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write ``ds`` to NetCDF-4 atomically, CF-1.10 clean in structure (see :func:`cf_layout`).

    Read it back with :func:`open_dataset` to get the same Dataset (string dimension
    coordinates included).
    """
    out, enc = cf_layout(ds)
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, engine="netcdf4", encoding=enc)
    return Path(path)
