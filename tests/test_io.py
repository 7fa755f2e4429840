"""Atomic writes: files get the mode a plain open() would give them."""

from __future__ import annotations

import os
import stat

import numpy as np
import pytest
import xarray as xr

from stochsep.io import atomic_path, current_umask, open_dataset, write_netcdf


@pytest.fixture
def umask():
    """Set the process umask for one test and restore it afterwards."""
    old = os.umask(0o022)
    os.umask(old)

    def set_mask(mask: int) -> None:
        os.umask(mask)

    yield set_mask
    os.umask(old)


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_current_umask_reads_without_changing_it(umask):
    umask(0o027)
    assert current_umask() == 0o027
    assert current_umask() == 0o027  # unchanged by the first read


@pytest.mark.parametrize(("mask", "mode"), [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_written_files_honour_the_umask(tmp_path, umask, mask, mode):
    umask(mask)
    ds = xr.Dataset({"x": ("sample", np.arange(3.0))}, coords={"sample": np.arange(3)})
    nc = write_netcdf(ds, tmp_path / "out" / "a.nc")
    assert _mode(nc) == mode
    np.testing.assert_array_equal(open_dataset(nc)["x"].values, ds["x"].values)
    txt = tmp_path / "out" / "summary.md"
    with atomic_path(txt) as tmp:
        tmp.write_text("text\n")
    assert _mode(txt) == mode
    assert txt.read_text() == "text\n"
    # no temporary file left behind
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.nc", "summary.md"]


def test_failed_write_leaves_nothing(tmp_path):
    target = tmp_path / "b.txt"
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("partial")
        raise RuntimeError("writer died")
    assert list(tmp_path.iterdir()) == []
