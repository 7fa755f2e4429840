"""Routing by capability: a row reaches only a variant that can run every one of its inputs.

The truth here is written by hand from what each compiled variant implements (the module
docstrings of :mod:`stochsep.core.lanes` and :mod:`stochsep.core.lane_steps`), not from the
routing's own capability table: plain, mode 0 calm; turbulent, mode 0 calm or turbulent, the
aircraft's plunge included; general, modes 0 and 1, calm or turbulent, without the plunge;
free, mode 3 calm without a C_m table; every lane a step to take and no flow field of the
aircraft, but the horseshoe on the plain and the turbulent lanes compiled with it (the plain,
calm rows only). Every other row runs on the reference kernel.
"""

from __future__ import annotations

import numpy as np
import pytest

import stochsep
from stochsep.core import drivers, kernel, layout, routing
from stochsep.engine import _build, _kernel_inputs
from tests.conftest import random_paper_samples

COLS = kernel.COLS
G0 = np.array([0.2, 5.0, 9.80665, 1.1, 0.26, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0])
assert G0.size == layout.NG


def can_run(
    variant: str,
    mode: int,
    level: int,
    cm_table: bool,
    t_max: float,
    flow: bool = False,
    plunge: bool = False,
) -> bool:
    """What each variant implements (written from the kernel, independently of routing.py)."""
    if t_max <= 0.0:
        return False
    calm = level < 0
    moves = plunge and not calm  # (the aircraft moves in turbulence only)
    return {
        "plain": mode == 0 and calm and not flow,
        "turb": mode == 0 and not flow,
        "general": mode in (0, 1) and not flow and not moves,
        "free": mode == 3 and calm and not cm_table and not flow,
        "plain_flow": mode == 0 and calm and flow,  # (``flow``: the horseshoe; a table: none)
        "turb_flow": mode == 0 and flow,
    }[variant]


#: the variants of each lane family (a row loads on a lane of the family its route names)
FAMILY = {
    "plain": layout.ROUTE_LANES,
    "turb": layout.ROUTE_LANES,
    "general": layout.ROUTE_LANES,
    "free": layout.ROUTE_FREE,
    "plain_flow": layout.ROUTE_FLOW,
    "turb_flow": layout.ROUTE_FLOW,
}


def _ints(modes, levels):
    n = len(modes)
    ints = np.zeros((layout.NI, n), np.int64)
    ints[layout.I_MODE] = modes
    ints[layout.I_LEVEL] = levels
    ints[layout.I_ROUTE] = -7  # (whatever it held: the routing overwrites it)
    return ints


def _where(ints, G, lo=0, hi=None):
    """Each row's runner: 'columns' or the variant whose block loads it (one runner a row)."""
    hi = ints.shape[1] if hi is None else hi
    r = routing.route(ints, G, lo, hi)
    runners: list[list[str]] = [[] for _ in range(hi - lo)]
    for i in r["columns"]:
        runners[i - lo].append("columns")
    for name in FAMILY:
        for b in r[name]:
            for i in range(b, min(hi, b + COLS)):
                if ints[layout.I_ROUTE, i] == FAMILY[name]:
                    runners[i - lo].append(name)
    assert all(len(r) == 1 for r in runners), runners
    return [r[0] for r in runners]


@pytest.mark.parametrize("t_max", [5.0, 0.0])
@pytest.mark.parametrize("cm_table", [False, True])
@pytest.mark.parametrize("level", [-1, 0, 2])
@pytest.mark.parametrize("mode", [0, 1, 2, 3, 4, 9])
def test_a_block_of_one_kind_goes_to_the_narrowest_variant_that_runs_it(
    mode, level, cm_table, t_max
):
    G = G0.copy()
    G[layout.G_TMAX] = t_max
    G[layout.G_CM_N] = 3.0 if cm_table else 0.0
    ints = _ints([mode] * (COLS + 3), [level] * (COLS + 3))
    where = _where(ints, G)
    able = [
        v for v in ("plain", "turb", "general", "free") if can_run(v, mode, level, cm_table, t_max)
    ]
    assert set(where) == {able[0] if able else "columns"}
    expect_route = layout.ROUTE_COLUMNS if not able else FAMILY[able[0]]
    assert np.all(ints[layout.I_ROUTE] == expect_route)


@pytest.mark.parametrize("seed", range(6))
def test_mixed_blocks_never_send_a_row_where_it_cannot_run(seed):
    rng = np.random.default_rng(seed)
    n = 3 * COLS + 5
    # blocks of few kinds, so that plain, turbulent and general blocks all occur
    modes = np.repeat(rng.choice([0, 0, 1, 2, 3, 4], size=(n + 3) // 4), 4)[:n]
    levels = np.where(rng.random(n) < 0.3, rng.integers(0, 3, n), -1)
    G = G0.copy()
    G[layout.G_CM_N] = 3.0 if seed % 3 == 2 else 0.0
    cm = bool(G[layout.G_CM_N] > 0)
    plunge = seed >= 3  # (then a block with held and plunging rows sends some to the reference)
    G[layout.G_PLUNGE] = 1.0 if plunge else 0.0
    lo = 2 if seed % 2 else 0  # (a batch may start inside the arrays)
    ints = _ints(modes, levels)
    where = _where(ints, G, lo, n)
    for i, w in zip(range(lo, n), where, strict=True):
        m, lev = int(modes[i]), int(levels[i])
        if w == "columns" and not plunge:
            # the reference kernel only where no lane variant runs the row
            assert not any(can_run(v, m, lev, cm, 5.0) for v in FAMILY), (i, m, lev)
        elif w != "columns":
            assert can_run(w, m, lev, cm, 5.0, plunge=plunge), (i, w, m, lev)
    assert routing.calm(ints, G) == bool(np.all(modes == 0) and np.all(levels < 0))


def test_calm_batch_is_false_for_any_feature():
    ints = _ints([0] * 10, [-1] * 10)
    assert drivers.calm_batch(ints, G0)
    for row, value in ((layout.I_MODE, 1), (layout.I_MODE, 3), (layout.I_LEVEL, 0)):
        bad = ints.copy()
        bad[row, 6] = value
        assert not drivers.calm_batch(bad, G0)
    G = G0.copy()
    G[layout.G_TMAX] = 0.0
    assert not drivers.calm_batch(ints, G)


@pytest.mark.parametrize("model", [layout.FLOW_HORSESHOE, layout.FLOW_TABLE])
def test_a_flow_field_takes_calm_constant_rows_to_its_lanes_and_the_rest_to_the_reference(model):
    """The horseshoe's rows of mode 0 to lanes; a table's rows all to the reference.

    Its rows go to the plain or the turbulent lanes compiled with it, a block with turbulent
    rows to the turbulent ones (its calm rows too).
    """
    n = 4 * COLS + 3
    modes = np.resize([0, 1, 3, 0, 2], n)
    levels = np.resize([-1, -1, 0], n)
    ints = _ints(modes, levels)
    G = G0.copy()
    G[layout.G_FLOW] = model
    assert not drivers.calm_batch(ints, G)
    for i, w in enumerate(_where(ints, G)):
        lanes = model == layout.FLOW_HORSESHOE and modes[i] == 0
        b = i - i % COLS  # (a block with a turbulent row of mode 0 takes the turbulent lanes)
        turb_block = np.any((modes[b : b + COLS] == 0) & (levels[b : b + COLS] >= 0))
        want = ("turb_flow" if turb_block else "plain_flow") if lanes else "columns"
        assert w == want, (i, modes[i], levels[i], w)
        assert w == "columns" or can_run(w, modes[i], levels[i], False, 5.0, flow=True)
    assert "turb_flow" not in _where(ints, G0)  # (the same rows without it: no flow lanes)
    calm = _ints(modes, np.full(n, -1))
    want = ["plain_flow" if model == layout.FLOW_HORSESHOE and m == 0 else "columns" for m in modes]
    assert _where(calm, G) == want


def test_the_plunge_takes_turbulent_rows_of_mode_0_to_the_turbulent_lanes():
    """The aircraft's plunge: the turbulent variant runs it, the general one does not.

    A block of held-attitude rows and plunging rows (which no one variant runs) takes the
    variant that runs most of its rows; the others go to the reference kernel.
    """
    n = 4 * COLS + 3
    modes = np.resize([0, 1, 3, 0, 2], n)
    levels = np.resize([-1, 0, -1, 0, 1], n)
    ints = _ints(modes, levels)
    G = G0.copy()
    G[layout.G_PLUNGE] = 1.0
    feats = routing.row_features(ints, G, 0, n)
    np.testing.assert_array_equal((feats & routing.FEAT_PLUNGE) != 0, levels >= 0)
    where = _where(ints, G)
    for i, w in enumerate(where):
        assert w == "columns" or can_run(w, modes[i], levels[i], False, 5.0, plunge=True), (i, w)
    # every turbulent row of mode 0 in a block of mode-0 rows only reaches the turbulent lanes
    ints = _ints(np.zeros(n, np.int64), levels)
    assert set(_where(ints, G)) == {"turb"}
    # calm rows of mode 1 with plunging rows of mode 0: one block, two variants' rows
    modes = np.resize([1, 0, 0], n)
    ints = _ints(modes, np.where(modes == 1, -1, 0))
    where = _where(ints, G)
    for i, w in enumerate(where):
        assert w == "columns" or can_run(
            w, modes[i], ints[layout.I_LEVEL, i], False, 5.0, plunge=True
        )
    assert "turb" in where and "columns" in where  # (the majority's variant, the rest demoted)


def test_a_block_the_turbulent_lanes_give_up_sends_its_plunge_rows_to_the_reference(
    monkeypatch,
):
    """Bit for bit against run_serial, with every turbulent block made to give up."""
    base = stochsep.load_config()
    cfg = stochsep.load_config(
        {**base, "aircraft": {**base["aircraft"], "gust_response": "plunge"}}
    )
    cfg = {**cfg, "seed": 5}
    n = 2 * COLS + 5
    args = list(_kernel_inputs(_build(random_paper_samples(n, 3, ("none", "strong")), cfg)))
    ref = np.zeros((kernel.NOUT, n))
    ref_flags = np.zeros(n, np.int64)
    kernel.run_serial(*args, ref, ref_flags)

    def give_up(*a):
        a[-1][:] = 1  # (gave_up: every block)

    monkeypatch.setattr(drivers, "_drive_turb", give_up)
    out = np.full((kernel.NOUT, n), np.nan)
    flags = np.full(n, -1, np.int64)
    drivers.run_batch(*args, out, flags)
    levels = args[1][layout.I_LEVEL]
    assert np.all(args[1][layout.I_ROUTE][levels >= 0] == layout.ROUTE_COLUMNS)
    np.testing.assert_array_equal(out.view(np.uint64), ref.view(np.uint64))
    np.testing.assert_array_equal(flags, ref_flags)


def _new_input(monkeypatch, rows):
    """A per-row input no variant declares: a new feature bit on the given rows."""
    new = 1 << 20
    assert all(new & v.features == 0 for v in routing.VARIANTS)
    plain_features = routing.row_features

    def with_new(ints, G, lo, hi):
        f = plain_features(ints, G, lo, hi)
        f[np.isin(np.arange(lo, hi), rows)] |= new
        return f

    monkeypatch.setattr(routing, "row_features", with_new)


def test_a_row_with_an_input_no_variant_has_runs_on_the_reference_kernel(monkeypatch):
    n = 2 * COLS
    ints = _ints([0] * n, [-1] * n)
    rows = [3, 7, COLS + 1]
    _new_input(monkeypatch, rows)
    assert not drivers.calm_batch(ints, G0)  # (the calm entry skips the routing: not for it)
    where = _where(ints, G0)
    assert [i for i, w in enumerate(where) if w == "columns"] == rows
    assert set(w for i, w in enumerate(where) if i not in rows) == {"plain"}


def test_the_lanes_load_no_row_routed_elsewhere(monkeypatch):
    """Bit for bit: a plain lane block skips the rows routed to the reference kernel."""
    cfg = dict(stochsep.load_config())
    cfg["seed"] = 99
    n = COLS + 9
    args = list(_kernel_inputs(_build(random_paper_samples(n, 4, ("none",)), cfg)))
    ints, G = args[1], args[2]
    assert drivers.calm_batch(ints, G)
    ref = np.zeros((kernel.NOUT, n))
    ref_flags = np.zeros(n, np.int64)
    kernel.run_serial(*args, ref, ref_flags)
    rows = [0, 5, COLS + 2]
    _new_input(monkeypatch, rows)
    off, plain, turb, general, free = drivers._blocks(ints, G, 0, n)
    assert off.tolist() == rows and plain.tolist() == [0, COLS]
    assert turb.size == general.size == free.size == 0
    out = np.full((kernel.NOUT, n), np.nan)
    flags = np.full(n, -1, np.int64)
    for b in plain:
        kernel._lanes_plain(*args, out, flags, b, min(n, b + COLS), kernel.LANES, 0.0)
    others = np.setdiff1d(np.arange(n), rows)
    assert np.all(np.isnan(out[:, rows])) and np.all(flags[rows] == -1)
    np.testing.assert_array_equal(out[:, others].view(np.uint64), ref[:, others].view(np.uint64))
    np.testing.assert_array_equal(flags[others], ref_flags[others])
    # and run_batch runs them on the reference kernel: the whole batch equals run_serial
    out[:] = np.nan
    drivers.run_batch(*args, out, flags)
    np.testing.assert_array_equal(out.view(np.uint64), ref.view(np.uint64))
    np.testing.assert_array_equal(flags, ref_flags)
