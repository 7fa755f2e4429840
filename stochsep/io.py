"""NetCDF input and output: clean errors on bad files, atomic writes (temp file + rename)."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import xarray as xr

from stochsep.errors import InputError

__all__ = ["open_dataset", "write_netcdf", "atomic_path", "current_umask"]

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
            return ds.load()
    except Exception as exc:  # noqa: BLE001 - any decoder failure is a bad input file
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


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write ``ds`` to NetCDF-4 atomically (compressed numeric variables)."""
    enc = {}
    for name, var in ds.data_vars.items():
        if var.dtype.kind in "fiub" and var.ndim > 0:
            enc[name] = {"zlib": True, "complevel": 1}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=enc)
    return Path(path)
