"""The Snakemake pipeline on a tiny study: every output against direct library calls."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import stochsep
from stochsep.fields import gather, impact_field, impact_table
from stochsep.io import open_dataset, write_netcdf
from stochsep.pipeline import chunk_bounds, run_config
from stochsep.sampling import envelope_design

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "data" / "tiny_config.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def snakemake_cmd(workdir: Path, *args: str) -> list[str]:
    """The Snakemake command line for the tiny config in ``workdir``."""
    return [
        *SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--configfile",
        str(TINY),
        "--directory",
        str(workdir),
        *args,
    ]


def snakemake(workdir: Path, *args: str, timeout: int = 300) -> subprocess.CompletedProcess:
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = snakemake_cmd(workdir, *args)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("tiny")
    snakemake(work, "--cores", "2")
    return work


def _data_equal(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_equal(a.drop_attrs(), b.drop_attrs())


def test_samples_follow_the_contract(tiny_run):
    cfg = stochsep.load_config(TINY)
    s = open_dataset(tiny_run / "results/samples/tiny.nc")
    _data_equal(s, envelope_design(cfg).assign_attrs(study="tiny"))
    assert {"study", "design", "seed", "config_sha256", "stochsep_version"} <= set(s.attrs)
    np.testing.assert_array_equal(s["sample"].values, np.arange(s.sizes["sample"]))
    # 3 stores x (7 x 19 points) x (1 none + 2 strong realisations)
    assert s.sizes["sample"] == 3 * 133 * 3
    assert s["airspeed"].attrs["units"] == "m s-1" and s["alpha"].attrs["units"] == "degree"


def test_gathered_evaluations_equal_a_direct_evaluation(tiny_run):
    cfg = stochsep.load_config(TINY)
    s = open_dataset(tiny_run / "results/samples/tiny.nc")
    ev = open_dataset(tiny_run / "results/evaluations/tiny.nc")
    direct = stochsep.evaluate(s, run_config(cfg, "tiny"))
    for name in (
        "impact",
        "min_clearance",
        "t_closest",
        "x_closest",
        "z_closest",
        "t_end",
        "store",
        "turbulence",
    ):
        np.testing.assert_array_equal(ev[name].values, direct[name].values, err_msg=name)
    assert set(np.unique(ev["store"].values)) == {"I", "II", "III"}


def test_impact_field_layout_and_values(tiny_run):
    cfg = stochsep.load_config(TINY)
    f = open_dataset(tiny_run / "results/fields/impact_field.nc")
    ev = open_dataset(tiny_run / "results/evaluations/tiny.nc")
    assert f["impact_probability"].dims == ("store", "turbulence", "airspeed", "alpha")
    assert list(f["turbulence"].values) == ["none", "strong"]
    assert f.sizes["airspeed"] == 6 and f.sizes["alpha"] == 18  # 5 m/s x 5 degree bins
    assert int(f["n_trials"].sum()) == ev.sizes["sample"]
    assert f.attrs["Conventions"] == "CF-1.10"
    for k in (
        "config_sha256",
        "stochsep_version",
        "git_commit",
        "seed",
        "date_created",
        "history",
        "source",
    ):
        assert k in f.attrs
    assert f["airspeed"].attrs["bounds"] == "airspeed_bnds" and "airspeed_bnds" in f
    np.testing.assert_array_equal(f["airspeed_bnds"].values[:, 0], np.arange(50, 80, 5))
    direct = impact_field(ev, cfg)
    for name in ("impact_probability", "n_trials", "n_impacts", "ci_lower", "ci_upper"):
        np.testing.assert_array_equal(f[name].values, direct[name].values)
    # each bin's probability equals the count ratio, and lies inside its interval
    p = f["impact_probability"].values
    assert np.all((f["ci_lower"].values <= p + 1e-12) & (p <= f["ci_upper"].values + 1e-12))


def test_table_matches_direct_counts(tiny_run):
    t = pd.read_csv(tiny_run / "results/tables/impact_probability.csv")
    ev = open_dataset(tiny_run / "results/evaluations/tiny.nc")
    direct = impact_table(ev)
    main = t[t["aero_model"] == "hoerner"].reset_index(drop=True)
    np.testing.assert_array_equal(main["n_impacts"].values, direct["n_impacts"].values)
    np.testing.assert_allclose(
        main["impact_percent"].values, direct["impact_percent"].values, atol=1e-4
    )
    row = main[(main.store == "I") & (main.turbulence == "none")].iloc[0]
    assert row["paper_percent"] == 19.43
    cfd = t[t["aero_model"] == "cfd-paper"]
    assert list(cfd["store"]) == ["II"] and cfd["paper_percent"].iloc[0] == 3.80
    md = (tiny_run / "results/tables/impact_probability.md").read_text()
    assert "| I | none | hoerner |" in md


def test_figures_calibration_summary_and_sensitivity_exist(tiny_run):
    r = tiny_run / "results"
    for name in (
        "figure3_impact_field",
        "figure5_cfd_paper",
        "example_trajectories",
        "sobol_indices",
    ):
        assert (r / f"figures/{name}.png").read_bytes()[:4] == b"\x89PNG"
        assert b"<svg" in (r / f"figures/{name}.svg").read_bytes()[:2000]
    import json

    cal = json.loads((r / "calibration/calibration.json").read_text())
    assert cal["key"] == "aircraft.tail.height" and cal["iterations"] >= 3
    assert abs(cal["fitted_probability"] - 0.1943) < 0.05
    sob = open_dataset(r / "sensitivity/sobol.nc")
    assert sob["ST"].dims == ("design", "output", "parameter")
    assert list(sob["parameter"].values) == ["mass", "length", "diameter"]
    assert set(sob["output"].values) == {"impact_probability", "mean_clearance"}
    pce = open_dataset(r / "sensitivity/pce.nc")
    assert "loo_error" in pce
    summary = (r / "summary.md").read_text()
    assert "19.43" in summary and "Calibration" in summary and "Sobol" in summary


def test_finished_run_rerun_does_nothing(tiny_run):
    proc = snakemake(tiny_run, "--cores", "2", "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_no_partial_files_left(tiny_run):
    assert not list((tiny_run / "results").rglob("*.part"))


def test_bit_identical_across_scatter_and_cores(tmp_path):
    target = "results/evaluations/tiny.nc"
    snakemake(tmp_path / "a", target, "--cores", "1", "--set-scatter", "evaluate=1")
    snakemake(tmp_path / "b", target, "--cores", "2", "--set-scatter", "evaluate=7")
    a = open_dataset(tmp_path / "a" / target)
    b = open_dataset(tmp_path / "b" / target)
    assert len(list((tmp_path / "b/results/evaluations/tiny").glob("chunk-*.nc"))) == 7
    _data_equal(a, b)


# ---------------------------------------------------------------- library pieces
def test_chunk_bounds_cover_every_row_once():
    for n in (0, 1, 7, 100, 1001):
        for k in (1, 3, 7, 8):
            rows = np.concatenate(
                [np.arange(*chunk_bounds(f"{i}-of-{k}", n)) for i in range(1, k + 1)]
            )
            np.testing.assert_array_equal(rows, np.arange(n))


def test_gather_keeps_order_and_string_widths():
    a = xr.Dataset({"store": ("sample", ["I"]), "x": ("sample", [1.0])}, coords={"sample": [2]})
    b = xr.Dataset(
        {"store": ("sample", ["III", "II"]), "x": ("sample", [2.0, 3.0])}, coords={"sample": [0, 1]}
    )
    g = gather([a, b], expected=3)
    assert list(g["store"].values) == ["III", "II", "I"]
    np.testing.assert_array_equal(g["sample"].values, [0, 1, 2])
    with pytest.raises(stochsep.InputError, match="expected 0..3"):
        gather([a, b], expected=4)
    with pytest.raises(stochsep.InputError, match="duplicated"):
        gather([a, a])


def test_atomic_write_leaves_nothing_on_failure(tmp_path, monkeypatch):
    target = tmp_path / "out.nc"

    def boom(self, path, *args, **kwargs):
        Path(path).write_bytes(b"partial")
        raise RuntimeError("killed")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError):
        write_netcdf(xr.Dataset({"x": ("a", [1.0])}), target)
    assert list(tmp_path.iterdir()) == []


def test_bad_config_stops_the_run_naming_the_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("aircraft: {mass: -1}\n")
    cmd = [
        *SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--configfile",
        str(bad),
        "--directory",
        str(tmp_path),
        "-n",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0
    assert "aircraft" in proc.stdout + proc.stderr and "mass" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()


def test_turbulence_effect_counts_flips_against_the_calm_twin():
    from stochsep.fields import turbulence_effect

    # two points; calm clearances +0.2 (clear) and -0.1 (impact); three strong realisations each
    c_calm = [0.2, -0.1]
    c_strong = [-0.1, 0.3, 0.25, -0.2, 0.05, -0.3]  # point 0: 1 of 3 hits; point 1: 1 of 3 clears
    ds = xr.Dataset(
        {
            "store": ("sample", ["I"] * 8),
            "turbulence": ("sample", ["none"] * 2 + ["strong"] * 6),
            "airspeed": ("sample", [60.0, 70.0] + [60.0] * 3 + [70.0] * 3),
            "alpha": ("sample", [50.0] * 8),
            "min_clearance": ("sample", np.array(c_calm + c_strong)),
        },
        coords={"sample": np.arange(8)},
    )
    ds["impact"] = ds["min_clearance"] <= 0
    eff = turbulence_effect(ds).iloc[0]
    assert eff["to_impact_percent"] == pytest.approx(100 / 6)
    assert eff["to_clear_percent"] == pytest.approx(100 / 6)
    assert eff["net_points"] == pytest.approx(0.0)
    d = np.array(c_strong) - np.repeat(c_calm, 3)
    assert eff["mean_change_m"] == pytest.approx(d.mean())
    assert eff["std_change_m"] == pytest.approx(d.std(ddof=1))


def test_default_study_builds_its_dag(tmp_path):
    """The default config validates in Snakemake (defaults filled) and plans every output."""
    cmd = [
        *SNAKEMAKE,
        "-s",
        str(REPO / "Snakefile"),
        "--configfile",
        str(REPO / "config/config.yaml"),
        "--directory",
        str(tmp_path),
        "-n",
        "--quiet",
        "rules",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = proc.stdout + proc.stderr
    for rule in ("evaluate", "impact_field", "calibrate", "sobol", "pce", "summary"):
        assert rule in out


def test_run_killed_mid_way_then_rerun_completes_without_partial_files(tmp_path, tiny_run):
    import signal
    import time

    work = tmp_path / "killed"
    work.mkdir()
    target = "results/evaluations/tiny.nc"
    cmd = snakemake_cmd(work, "--cores", "1", target)
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    chunks = work / "results/evaluations/tiny"
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not list(chunks.glob("chunk-*.nc")):
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # mid-way: at least one chunk written, gather not yet
    proc.wait(timeout=30)
    assert list(chunks.glob("chunk-*.nc")) and not (work / target).exists()
    snakemake(work, "--unlock", target)  # a hard kill leaves Snakemake's lock behind
    snakemake(work, "--cores", "2", "--rerun-incomplete", target)
    assert not list((work / "results").rglob("*.part"))
    _data_equal(open_dataset(work / target), open_dataset(tiny_run / target))


def test_atomic_write_removes_a_killed_writers_temporary_file(tmp_path):
    target = tmp_path / "out.nc"
    stale = tmp_path / ".out.nc.abc123.part"
    stale.write_bytes(b"half a file")
    write_netcdf(xr.Dataset({"x": ("a", [1.0])}), target)
    assert not stale.exists() and open_dataset(target)["x"].values.tolist() == [1.0]
