"""Argument checks and the alignment of designs with model outputs, for both methods."""

from __future__ import annotations

import json
import numbers
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import xarray as xr

from stochsep.errors import ConfigError, InputError

Model = Callable[[xr.Dataset], xr.Dataset]

# Independent stream for SALib's bootstrap (see _bootstrap_seed).
_BOOTSTRAP_STREAM = 0x5A17E111


def _check_int(value: Any, name: str, *, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ConfigError(f"{name}: got {value!r}; must be an integer >= {minimum}")
    return int(value)


def _check_seed(seed: Any) -> int:
    return _check_int(seed, "seed", minimum=0)


def _check_power_of_two(value: Any, name: str) -> int:
    ok = (
        not isinstance(value, bool)
        and isinstance(value, numbers.Integral)
        and int(value) > 0
        and (value & (value - 1)) == 0
    )
    if not ok:
        raise ConfigError(
            f"{name}: got {value!r}; must be a positive power of two (e.g. 256, 1024, 4096) "
            "for the Sobol' sequence to keep its balance properties"
        )
    return int(value)


def _bootstrap_seed(seed: int) -> int:
    """Derive a non-zero bootstrap seed for SALib.

    SALib's ``analyze`` tests ``if seed:``, so ``seed=0`` would silently fall
    back to the global NumPy RNG. A seed derived from ``seed`` via
    :class:`numpy.random.SeedSequence` is never zero.
    """
    state = np.random.SeedSequence([seed, _BOOTSTRAP_STREAM]).generate_state(1, np.uint32)
    return int(state[0]) + 1


def _design_parameter_names(design: xr.Dataset) -> list[str]:
    """Parameter names in design-column order (attr ``parameters``, JSON list)."""
    raw = design.attrs.get("parameters")
    if raw is None:
        return [str(v) for v in design.data_vars]
    names = json.loads(raw) if isinstance(raw, str) else [str(v) for v in raw]
    missing = [n for n in names if n not in design.data_vars]
    if missing:
        raise InputError(
            f"design: parameter variable {missing[0]!r} listed in attrs['parameters'] is "
            f"missing; variables present: {sorted(map(str, design.data_vars))}"
        )
    return names


def _as_dataset(outputs: xr.Dataset | xr.DataArray, name: str = "outputs") -> xr.Dataset:
    if isinstance(outputs, xr.DataArray):
        if outputs.name is None:
            raise InputError(f"{name}: got an unnamed DataArray; name it or pass a Dataset")
        return outputs.to_dataset()
    if not isinstance(outputs, xr.Dataset):
        raise InputError(f"{name}: got {type(outputs).__name__}; must be an xarray.Dataset")
    return outputs


def _select_outputs(outputs: xr.Dataset, names: str | Sequence[str] | None) -> xr.Dataset:
    if names is None:
        return outputs
    wanted = [names] if isinstance(names, str) else list(names)
    missing = [n for n in wanted if n not in outputs.data_vars]
    if missing or not wanted:
        raise ConfigError(
            f"outputs: got {names!r}; must name variables of the model output, "
            f"available: {sorted(map(str, outputs.data_vars))}"
        )
    return outputs[wanted]


def _align(design: xr.Dataset, outputs: xr.Dataset) -> tuple[xr.Dataset, xr.Dataset]:
    """Sort design and outputs by the ``sample`` coordinate and check they match."""
    for label, ds in (("design", design), ("outputs", outputs)):
        if "sample" not in ds.coords:
            raise InputError(
                f"{label}: has no 'sample' coordinate (dims {dict(ds.sizes)}); "
                "design and outputs must carry the sample ids of sobol_design/pce_design"
            )
        if ds.indexes["sample"].has_duplicates:
            dup = ds.indexes["sample"][ds.indexes["sample"].duplicated()][0]
            raise InputError(f"{label}.sample: duplicate sample id {dup!r}")
    d = design.sortby("sample")
    o = outputs.sortby("sample")
    ds_ids, out_ids = d["sample"].values, o["sample"].values
    if ds_ids.shape != out_ids.shape or not np.array_equal(ds_ids, out_ids):
        extra = np.setdiff1d(out_ids, ds_ids)
        lacking = np.setdiff1d(ds_ids, out_ids)
        raise InputError(
            "outputs.sample: sample coordinates do not match the design "
            f"({out_ids.size} output vs {ds_ids.size} design samples; "
            f"first missing from outputs: {lacking[:1].tolist()}, "
            f"first not in design: {extra[:1].tolist()}); all design samples are required"
        )
    return d, o


def _output_matrix(outputs: xr.Dataset) -> tuple[list[str], np.ndarray]:
    """Return output names and values, shape (N, n_outputs), checking for NaN."""
    names = [str(v) for v in outputs.data_vars]
    if not names:
        raise InputError("outputs: contains no data variables")
    cols = []
    for name in names:
        da = outputs[name]
        if da.dims != ("sample",):
            raise InputError(
                f"outputs.{name}: has dims {da.dims}; must be exactly ('sample',) "
                "(stack or select extra dimensions first)"
            )
        if not np.issubdtype(da.dtype, np.number) or np.issubdtype(da.dtype, np.complexfloating):
            raise InputError(f"outputs.{name}: has dtype {da.dtype}; must be real numeric")
        values = np.asarray(da.values, dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            sid = outputs["sample"].values[bad[0]]
            raise InputError(
                f"outputs.{name}: non-finite value {values[bad[0]]!r} at sample {sid!r}; "
                "all outputs must be finite"
            )
        cols.append(values)
    return names, np.column_stack(cols)


def _is_constant(y: np.ndarray) -> bool:
    """True if ``y`` varies by no more than floating-point noise."""
    scale = max(float(np.max(np.abs(y))), np.finfo(float).tiny)
    return bool(float(np.ptp(y)) <= 8 * np.finfo(float).eps * scale)


def _warn_constant(name: str) -> None:
    warnings.warn(
        f"output {name!r} is constant over the design (zero variance); "
        "its sensitivity indices are NaN",
        RuntimeWarning,
        stacklevel=3,
    )


def _index_attrs(ds: xr.Dataset) -> xr.Dataset:
    """Attach ``long_name`` and ``units`` to every sensitivity-index variable."""
    long_names = {
        "S1": "first-order Sobol' index",
        "S1_conf": "half-width of the bootstrap confidence interval of S1",
        "ST": "total-order Sobol' index",
        "ST_conf": "half-width of the bootstrap confidence interval of ST",
        "S2": "second-order Sobol' index",
        "S2_conf": "half-width of the bootstrap confidence interval of S2",
        "loo_error": "relative leave-one-out error of the PCE surrogate (PRESS / N / var)",
    }
    for name, da in ds.data_vars.items():
        da.attrs.update(long_name=long_names[str(name)], units="1")
    ds["output"].attrs.update(long_name="output variable")
    ds["parameter"].attrs.update(long_name="uncertain input parameter")
    if "parameter_2" in ds.coords:
        ds["parameter_2"].attrs.update(long_name="second uncertain input parameter")
    return ds


def _run_model(model: Model, design: xr.Dataset) -> xr.Dataset:
    """Evaluate ``model`` on ``design``; attach the sample ids if the model dropped them."""
    out = _as_dataset(model(design), name="model(design)")
    if "sample" not in out.coords and out.sizes.get("sample") == design.sizes["sample"]:
        out = out.assign_coords(sample=design["sample"].values)
    return out
