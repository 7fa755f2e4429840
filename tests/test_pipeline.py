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
from stochsep import paper
from stochsep.fields import gather, impact_field, impact_table
from stochsep.io import open_dataset, write_netcdf
from stochsep.pipeline import (
    chunk_bounds,
    rule_params,
    run_config,
    step_evaluate,
    step_field,
    step_gather,
    step_gather_statistics,
)
from stochsep.sampling import design_points, envelope_design, n_trajectories, point_of, samples_of
from stochsep.study import CLEARANCE_QUANTUM, clearance_moments

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "data" / "tiny_config.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
R = "results/tiny"  # every output of the tiny study lives under results/<study>/
OUTPUTS = ("impact", "min_clearance", "t_closest", "x_closest", "z_closest", "t_end")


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


def snakemake(workdir: Path, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = snakemake_cmd(workdir, *args)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory, warm_kernels) -> Path:
    work = tmp_path_factory.mktemp("tiny")
    snakemake(work, "--cores", "2")
    return work


def _data_equal(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_equal(a.drop_attrs(), b.drop_attrs())


def test_design_follows_the_contract(tiny_run):
    cfg = stochsep.load_config(TINY)
    d = open_dataset(tiny_run / f"{R}/design/envelope.nc")
    _data_equal(d, design_points(cfg))
    assert {"study", "design", "seed", "config_sha256", "stochsep_version"} <= set(d.attrs)
    # 3 stores x 2 levels x (7 x 19 points); 1 realisation at none, 2 at strong
    assert d.sizes["point"] == 3 * 2 * 133
    assert n_trajectories(d) == d.attrs["n_trajectories"] == 3 * 133 * 3
    assert d["airspeed"].attrs["units"] == "m s-1" and d["alpha"].attrs["units"] == "degree"
    # the implicit samples are the rows of the materialised table, keys included
    _data_equal(samples_of(d, 0, n_trajectories(d)), envelope_design(cfg))


def test_gathered_records_equal_a_direct_evaluation(tiny_run):
    cfg = stochsep.load_config(TINY)
    ev = open_dataset(tiny_run / f"{R}/evaluations/envelope.nc")
    direct = stochsep.evaluate(envelope_design(cfg), run_config(cfg, "envelope"))
    for name in (*OUTPUTS, "store", "turbulence"):
        np.testing.assert_array_equal(ev[name].values, direct[name].values, err_msg=name)
    assert set(np.unique(ev["store"].values)) == {"I", "II", "III"}
    assert ev.attrs["records"] == "all"


def test_streamed_field_equals_the_field_of_the_records(tiny_run):
    """The impact field binned from per-point statistics equals the one from the records.

    It equals, bit for bit, the field binned from every trajectory's record.
    """
    cfg = stochsep.load_config(TINY)
    f = open_dataset(tiny_run / f"{R}/fields/impact_field.nc")
    ev = open_dataset(tiny_run / f"{R}/evaluations/envelope.nc")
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
    p = f["impact_probability"].values
    assert np.all((f["ci_lower"].values <= p + 1e-12) & (p <= f["ci_upper"].values + 1e-12))


def test_statistics_equal_the_records_point_by_point(tiny_run):
    st = open_dataset(tiny_run / f"{R}/statistics/envelope.nc")
    ev = open_dataset(tiny_run / f"{R}/evaluations/envelope.nc")
    p = point_of(st, ev["sample"].values)
    c = ev["min_clearance"].values
    np.testing.assert_array_equal(
        st["n_trials"].values, np.bincount(p, minlength=st.sizes["point"])
    )
    np.testing.assert_array_equal(
        st["n_impacts"].values, np.bincount(p, weights=ev["impact"].values).astype(int)
    )
    cmin = np.full(st.sizes["point"], np.inf)
    np.minimum.at(cmin, p, c)
    np.testing.assert_array_equal(st["clearance_min"].values, cmin)
    s1, s2 = clearance_moments(st)
    # fixed point: each term is rounded to 2**-20 m (m2), so a sum of n terms is within n/2 units
    n = st["n_trials"].values
    tol = n * CLEARANCE_QUANTUM / 2 + 1e-12
    assert np.all(np.abs(s1 - np.bincount(p, weights=c)) <= tol)
    assert np.all(np.abs(s2 - np.bincount(p, weights=c * c)) <= tol)
    np.testing.assert_array_equal(st["clearance_histogram"].sum("clearance_bin").values, n)


def test_table_is_the_trapezoid_integral_of_the_records(tiny_run):
    """Table 2 cells are integrals over the envelope.

    They are recomputed here from the records by numpy's trapezoid rule on the 7 x 19 grid (a
    second implementation).
    """
    t = pd.read_csv(tiny_run / f"{R}/tables/impact_probability.csv")
    ev = open_dataset(tiny_run / f"{R}/evaluations/envelope.nc")
    direct = impact_table(ev)
    main = t[t["run"] == "envelope"].reset_index(drop=True)
    assert set(main["aero_model"]) == {"hoerner"}
    np.testing.assert_array_equal(main["n_impacts"].values, direct["n_impacts"].values)
    v, a = np.linspace(50, 80, 7), np.linspace(0, 90, 19)
    for _, row in main.iterrows():
        m = (ev["store"].values == row["store"]) & (ev["turbulence"].values == row["turbulence"])
        hit = ev["impact"].values[m].astype(float).reshape(7, 19, -1).mean(axis=2)
        p = np.trapezoid(np.trapezoid(hit, a, axis=1), v) / (30 * 90)
        assert row["impact_percent"] == pytest.approx(100 * p, abs=5e-5)  # CSV: 4 decimals
        if row["turbulence"] == "none":
            assert row["interval_kind"].startswith("discretisation") and row["mc_se_percent"] == 0
            coarse = np.trapezoid(np.trapezoid(hit[::2, ::2], a[::2], axis=1), v[::2]) / 2700
            assert row["discretisation_percent"] == pytest.approx(100 * abs(p - coarse), abs=5e-5)
        else:
            assert row["interval_kind"].startswith("Monte Carlo") and row["mc_se_percent"] > 0
    row = main[(main.store == "I") & (main.turbulence == "none")].iloc[0]
    assert row["paper_percent"] == paper.TABLE2["I"]["none"]
    cfd = t[t["aero_model"] == "cfd-paper"]
    assert list(cfd["store"]) == ["II"] and cfd["paper_percent"].iloc[0] == paper.FIGURE5_PERCENT
    md = (tiny_run / f"{R}/tables/impact_probability.md").read_text()
    assert "| I | none | hoerner | envelope |" in md


def test_figures_calibration_summary_and_sensitivity_exist(tiny_run):
    r = tiny_run / R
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
    assert cal["branch"] in ("increasing", "decreasing") and len(cal["bracket"]) == 2
    sob = open_dataset(r / "sensitivity/sobol.nc")
    assert sob["ST"].dims == ("design", "output", "parameter")
    assert list(sob["parameter"].values) == ["mass", "length", "diameter"]
    assert set(sob["output"].values) == {"impact_probability", "mean_clearance"}
    pce = open_dataset(r / "sensitivity/pce.nc")
    assert "loo_error" in pce
    summary = (r / "summary.md").read_text()
    assert "19.43" in summary and "Calibration" in summary and "Sobol" in summary
    # nothing of the study is written outside results/<study>/
    assert sorted(p.name for p in (tiny_run / "results").iterdir()) == ["tiny"]
    # the sensitivity stage writes no per-trajectory file: one row per design sample
    out = open_dataset(r / "sensitivity/evaluations/relative-II-sobol.nc")
    smp = open_dataset(r / "sensitivity/samples/relative-II-sobol.nc")
    assert out.sizes["sample"] == smp.sizes["sample"]


def test_finished_run_rerun_does_nothing(tiny_run):
    proc = snakemake(tiny_run, "--cores", "2", "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_no_partial_files_left(tiny_run):
    assert not list((tiny_run / "results").rglob("*.part"))


def test_chunk_counts_1_3_7_give_identical_outputs(tmp_path, tiny_run, warm_kernels):
    """3 chunks (the fixture's Snakemake run); 1 and 7 chunks through the rules' steps."""
    targets = [
        f"{R}/statistics/envelope.nc",
        f"{R}/fields/impact_field.nc",
        f"{R}/evaluations/envelope.nc",
    ]
    cfg = stochsep.load_config(TINY)
    design = str(tiny_run / f"{R}/design/envelope.nc")
    for n in (1, 7):
        work = tmp_path / f"chunks-{n}"
        partials, records = [], []
        for i in range(1, n + 1):
            partials.append(str(work / f"partial-{i}.nc"))
            records.append(str(work / f"records-{i}.nc"))
            step_evaluate(
                design,
                rule_params(cfg, "evaluate"),
                f"{i}-of-{n}",
                partials[-1],
                records[-1],
                threads=2,
            )
        step_gather_statistics(partials, design, str(work / targets[0]))
        step_field(str(work / targets[0]), rule_params(cfg, "impact_field"), str(work / targets[1]))
        step_gather(records, design, str(work / targets[2]))
        for t in targets:
            _data_equal(open_dataset(work / t), open_dataset(tiny_run / t))


def test_every_netcdf_output_is_cf_clean(tiny_run):
    from tests.cf_check import assert_cf_clean

    files = sorted((tiny_run / R).rglob("*.nc"))
    assert len(files) > 20
    for f in files:
        assert_cf_clean(f)


# ---------------------------------------------------------------- incremental reruns
def _dry_run(work: Path, tmp_path: Path, edit: str) -> tuple[dict[str, int], str]:
    """Jobs that ``snakemake -n`` schedules in a finished tiny run after a config edit."""
    import yaml

    cfg = yaml.safe_load(TINY.read_text())
    for dotted, value in yaml.safe_load(edit).items():
        node = cfg
        parts = dotted.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    edited = tmp_path / "edited.yaml"
    edited.write_text(yaml.safe_dump(cfg))
    cmd = snakemake_cmd(work, "-n", "--cores", "2")
    cmd[cmd.index(str(TINY))] = str(edited)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    jobs: dict[str, int] = {}
    if "Job stats:" in out:
        table = out.split("Job stats:")[1].split("\n\n")[0].splitlines()[3:]
        for line in table:
            name, count = line.split()
            if name != "total":
                jobs[name] = int(count)
    return jobs, out


EVALUATIONS = {
    "sample",
    "evaluate",
    "gather_statistics",
    "gather_evaluations",
    "sensitivity_sample",
    "sensitivity_evaluate",
    "calibrate",
    "release_limit",
    "temperature",
    "free_pitch",
}


def test_editing_a_field_setting_reruns_no_evaluation(tiny_run, tmp_path):
    jobs, out = _dry_run(tiny_run, tmp_path, "{fields.alpha_bin: 10.0}")
    assert "impact_field" in jobs and not EVALUATIONS & set(jobs), jobs
    assert "fields.alpha_bin=10.0" in out and "fields.alpha_bin=5.0" in out
    assert "aircraft.mass" not in out  # the reason names the edited key, not the config


def test_editing_a_figure_setting_reruns_only_its_figure(tiny_run, tmp_path):
    jobs, _ = _dry_run(
        tiny_run, tmp_path, "{figures.examples: [{store: I, airspeed: 60.0, alpha: 40.0}]}"
    )
    assert set(jobs) == {"example_trajectories", "all"}, jobs


def test_editing_an_analysis_setting_reruns_only_the_analysis(tiny_run, tmp_path):
    jobs, out = _dry_run(tiny_run, tmp_path, "{sensitivity.n_resamples: 60}")
    assert "sobol" in jobs and not EVALUATIONS & set(jobs) and "pce" not in jobs, jobs
    assert "sensitivity.n_resamples=60" in out


def test_editing_a_release_target_reruns_only_the_release_stage(tiny_run, tmp_path):
    jobs, out = _dry_run(tiny_run, tmp_path, "{release_limit.targets: [0.02]}")
    assert set(jobs) == {"release_limit", "summary", "all"}, jobs
    assert "release_limit.targets=[0.02]" in out


def test_release_and_temperature_stages_reach_the_summary(tiny_run):
    from stochsep.release import release_study

    r = tiny_run / R
    got = open_dataset(r / "release/release_limit.nc")
    ref = release_study(TINY, threads=2)
    for name in (
        "impact_probability",
        "ci_lower",
        "ci_upper",
        "n_calls",
        "method",
        "release_limit",
    ):
        np.testing.assert_array_equal(got[name].values, ref[name].values, err_msg=name)
    assert got["release_limit"].attrs["units"] == "m s-1"
    assert got["release_limit_knots"].attrs["units"] == "knot"
    assert got["impact_probability"].dims == ("store", "turbulence", "airspeed")
    assert (r / "figures/release_limit.png").read_bytes()[:4] == b"\x89PNG"
    summary = (r / "summary.md").read_text()
    assert "## Release airspeed limit" in summary
    temp = open_dataset(r / "temperature/temperature.nc")
    assert temp["impact_probability"].dims == ("store", "isa_offset")
    assert (r / "figures/temperature.png").read_bytes()[:4] == b"\x89PNG"
    assert pd.read_csv(r / "tables/temperature.csv").shape == (13, 5)
    assert "## Temperature" in summary and "points (least-squares slope)" in summary
    from stochsep.free_pitch import free_pitch_study

    free = open_dataset(r / "free_pitch/free_pitch.nc")
    ref_free = free_pitch_study(TINY, threads=2)
    np.testing.assert_array_equal(
        free["impact_probability"].values, ref_free["impact_probability"].values
    )
    assert pd.read_csv(r / "tables/free_pitch.csv").shape[0] == 2
    assert (r / "figures/free_pitch.png").read_bytes()[:4] == b"\x89PNG"
    assert "## Pitching dynamics" in summary
    for lv in ("none", "strong"):
        lim = float(got["release_limit"].sel(store="II", turbulence=lv, target=0.01))
        cell = f"{lim:g} m/s ({lim / 0.514444:.0f} KTAS)" if np.isfinite(lim) else "none"
        assert f"| II | {lv} | {cell} |" in summary


def test_editing_the_aircraft_reruns_the_evaluations(tiny_run, tmp_path):
    jobs, out = _dry_run(tiny_run, tmp_path, "{aircraft.mass: 50000.0}")
    assert jobs["evaluate"] == 6 and "calibrate" in jobs and "sensitivity_evaluate" in jobs
    assert "sample" not in jobs  # the design does not depend on the aircraft
    assert "aircraft.mass=50000.0" in out


def test_a_second_study_changes_none_of_the_first_studys_files(tiny_run, tmp_path):
    import hashlib
    import shutil

    work = tmp_path / "two"
    shutil.copytree(tiny_run, work, symlinks=True)
    before = {
        p: hashlib.sha256(p.read_bytes()).hexdigest() for p in (work / R).rglob("*") if p.is_file()
    }
    other = tmp_path / "other.yaml"
    other.write_text(TINY.read_text().replace("study: tiny", "study: other"))
    cmd = snakemake_cmd(work, "--cores", "2", "results/other/fields/impact_field.nc")
    cmd[cmd.index(str(TINY))] = str(other)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    after = {
        p: hashlib.sha256(p.read_bytes()).hexdigest() for p in (work / R).rglob("*") if p.is_file()
    }
    assert after == before
    assert (work / "results/other/fields/impact_field.nc").exists()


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
    with pytest.raises(stochsep.InputError, match=r"expected 0\.\.3"):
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


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("aircraft: {mass: -1}\n", ("aircraft", "mass")),  # Snakemake's validate
        ("release_limit: {targets: [1.5]}\n", ("release_limit", "targets")),  # was the job's
        ("calibrate: {store: IV}\n", ("'calibrate.store'",)),  # load_config; was the job's
    ],
)
def test_bad_config_stops_the_run_naming_the_key(tmp_path, text, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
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
    assert all(w in proc.stdout + proc.stderr for w in words)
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
    for rule in (
        "evaluate",
        "impact_field",
        "calibrate",
        "aircraft_models",
        "sobol",
        "pce",
        "summary",
    ):
        assert rule in out


def test_run_killed_mid_way_then_rerun_completes_without_partial_files(tmp_path, tiny_run):
    import signal
    import time

    work = tmp_path / "killed"
    work.mkdir()
    target = f"{R}/statistics/envelope.nc"
    cmd = snakemake_cmd(work, "--cores", "1", target)
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    chunks = work / f"{R}/partials/envelope"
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
