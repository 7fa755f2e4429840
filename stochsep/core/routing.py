"""Routing by capability: which compiled variant may run each trajectory.

Each row's inputs give it a set of *features* (:func:`row_features`: the attitude held on
Hoerner's model, turbulence, the attitude free, tabulated aerodynamics, a tabulated C_m, no
step to take, the aircraft's flow field). Each variant declares the features it can run (:data:`VARIANTS`); the reference
kernel (:func:`stochsep.core.reference.run_column`) runs every row. A row goes to the lane
family whose widest variant holds all its features, else to the reference kernel; a column
block of the held-attitude family goes to the first of its variants that holds the union of
its rows' features. The route is written into the row (``I[I_ROUTE]``) and the lanes load only
the rows of their own route, so a row can reach no variant that lacks one of its features.

A new per-row input is a new feature bit set in :func:`row_features`: until a variant declares
it, its rows run on the reference kernel. The aircraft's flow field (:data:`FEAT_FLOW`) was the
first: the horseshoe vortex's calm rows of mode 0 run on the plain lanes compiled with it
(``plain_flow``, a family of its own, which needs it), a block with its turbulent rows of
mode 0 on the turbulent lanes compiled with it (``turb_flow``, the same family), every other
row with a flow field on the reference kernel (a surveyed table's rows all:
:data:`FEAT_FLOW_TABLE`). The aircraft's plunge
(:data:`FEAT_PLUNGE`) was the second: its turbulent rows of mode 0 run on the turbulent lanes,
which carry it (a calm row's aircraft does not move, so it keeps its lane); the general
variant does not, so a block that needs both, or a turbulent block that gives up, sends its
plunge rows to the reference kernel (:func:`demote`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from stochsep.core.layout import (
    FLOW_HORSESHOE,
    FLOW_NONE,
    G_CM_N,
    G_FLOW,
    G_PLUNGE,
    G_TMAX,
    I_LEVEL,
    I_MODE,
    I_ROUTE,
    MODE_CONSTANT,
    MODE_FREE_HOERNER,
    MODE_FREE_TABLE,
    MODE_HOERNER,
    MODE_TABLE,
    ROUTE_COLUMNS,
    ROUTE_FLOW,
    ROUTE_FREE,
    ROUTE_LANES,
)
from stochsep.core.rng import COLS

#: Hoerner's model at the instantaneous angle of attack, the attitude held (mode 1)
FEAT_HELD_HOERNER = 1
#: turbulence (a gust row, I_LEVEL >= 0)
FEAT_TURB = 2
#: the attitude free (modes 3, 4)
FEAT_FREE = 4
#: tabulated aerodynamics (modes 2, 4)
FEAT_TABLE = 8
#: a tabulated C_m(alpha) on a free-attitude row (G_CM_N > 0)
FEAT_CM_TABLE = 16
#: no step to take (t_max <= 0)
FEAT_NO_STEP = 32
#: an aerodynamic mode no variant knows
FEAT_UNKNOWN_MODE = 64
#: the aircraft's flow field at the store, the horseshoe vortex (G_FLOW; theory §4.4)
FEAT_FLOW = 128
#: the aircraft's flow field from a surveyed table (or a model no variant knows)
FEAT_FLOW_TABLE = 256
#: the aircraft's plunge in the same gusts (G_PLUNGE; theory §4.5), on a turbulent row
FEAT_PLUNGE = 512

#: the features of each aerodynamic mode
MODE_FEATURES = {
    MODE_CONSTANT: 0,
    MODE_HOERNER: FEAT_HELD_HOERNER,
    MODE_TABLE: FEAT_TABLE,
    MODE_FREE_HOERNER: FEAT_FREE,
    MODE_FREE_TABLE: FEAT_FREE | FEAT_TABLE,
}


#: :data:`MODE_FEATURES` as a table by mode (modes 0 .. 4)
_MODE_LUT = np.array([MODE_FEATURES[m] for m in range(len(MODE_FEATURES))], np.int64)


class Variant(NamedTuple):
    """A compiled lane variant: its name, its route (family), the features it runs.

    ``needs``: the features a row must have for it (a variant compiled for one input alone,
    the horseshoe's plain lanes).
    """

    name: str
    route: int
    features: int
    needs: int = 0

    def holds(self, feats: np.ndarray) -> np.ndarray:
        """Whether it runs rows of these features (bool, the shape of ``feats``)."""
        return ((feats & ~self.features) == 0) & ((feats & self.needs) == self.needs)


#: the lane variants, each family's narrowest first (a block takes the first that holds its
#: rows' features); the turbulent variant's fallback, the general one, holds all of its
#: features but the plunge
VARIANTS: tuple[Variant, ...] = (
    Variant("plain_flow", ROUTE_FLOW, FEAT_FLOW, needs=FEAT_FLOW),
    Variant("turb_flow", ROUTE_FLOW, FEAT_FLOW | FEAT_TURB | FEAT_PLUNGE, needs=FEAT_FLOW),
    Variant("plain", ROUTE_LANES, 0),
    Variant("turb", ROUTE_LANES, FEAT_TURB | FEAT_PLUNGE),
    Variant("general", ROUTE_LANES, FEAT_HELD_HOERNER | FEAT_TURB),
    Variant("free", ROUTE_FREE, FEAT_FREE),
)

#: each lane family's route and its variants: a row goes to the first family one of whose
#: variants holds it (the horseshoe's calm rows to its plain lanes before the turbulent ones)
FAMILIES: tuple[tuple[int, tuple[Variant, ...]], ...] = tuple(
    (route, tuple(v for v in VARIANTS if v.route == route))
    for route in (ROUTE_FLOW, ROUTE_LANES, ROUTE_FREE)
)


def row_features(I: np.ndarray, G: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """The features of rows [lo, hi): int64 (hi - lo,), a sum of the ``FEAT_*`` bits.

    Parameters
    ----------
    I : int64 array, shape (NI, n)
        The kernel's integer rows (:mod:`stochsep.core.layout`).
    G : float64 array, shape (NG,)
        The study's integration constants.
    lo, hi : int
        The rows.
    """
    mode = I[I_MODE, lo:hi]
    known = (mode >= 0) & (mode < _MODE_LUT.size)
    feats = np.where(known, _MODE_LUT[np.where(known, mode, 0)], FEAT_UNKNOWN_MODE)
    feats |= (I[I_LEVEL, lo:hi] >= 0) * FEAT_TURB
    if G[G_CM_N] > 0:
        feats |= (feats & FEAT_FREE != 0) * FEAT_CM_TABLE
    if not 0.0 < G[G_TMAX] - 1e-12:
        feats |= FEAT_NO_STEP
    if G[G_FLOW] == FLOW_HORSESHOE:
        feats |= FEAT_FLOW
    elif G[G_FLOW] != FLOW_NONE:
        feats |= FEAT_FLOW_TABLE
    if G[G_PLUNGE] != 0.0:
        feats |= (I[I_LEVEL, lo:hi] >= 0) * FEAT_PLUNGE
    return feats


def route(I: np.ndarray, G: np.ndarray, lo: int, hi: int) -> dict[str, np.ndarray]:
    """Route rows [lo, hi), writing each row's route into ``I[I_ROUTE, lo:hi]``.

    Returns
    -------
    dict
        ``"columns"``: the rows (int64, absolute) for the reference kernel; for each variant of
        :data:`VARIANTS` by name, the starts (int64) of the column blocks of COLS rows from lo
        that it runs (a block of the held-attitude family takes the first variant holding every
        feature of its rows of that family; a block without such rows, none). A block that no
        variant holds takes the one that holds most of its rows, and the others go to the
        reference kernel (:func:`demote`).
    """
    feats = row_features(I, G, lo, hi)
    routes = np.full(hi - lo, ROUTE_COLUMNS, np.int64)
    for fam, variants in reversed(FAMILIES):  # (the first family wins)
        held = np.zeros(hi - lo, bool)
        for v in variants:
            held |= v.holds(feats)
        routes[held] = fam
    I[I_ROUTE, lo:hi] = routes
    starts = np.arange(lo, hi, COLS, dtype=np.int64)
    first = starts - lo  # (each block's first row in the batch)
    blocks: dict[str, np.ndarray] = {"columns": np.flatnonzero(routes == ROUTE_COLUMNS) + lo}
    for fam, _held in FAMILIES:
        of_fam = routes == fam
        if hi <= lo:
            mine = np.zeros(0, bool)
            union = np.zeros(0, np.int64)
        else:
            mine = np.logical_or.reduceat(of_fam, first)
            union = np.bitwise_or.reduceat(np.where(of_fam, feats, 0), first)
        left = mine.copy()
        for v in VARIANTS:
            if v.route != fam:
                continue
            take = left & ((union & ~v.features) == 0)  # (a family's rows have its needs)
            blocks[v.name] = starts[take]
            left &= ~take
        for b in starts[left]:  # (rare: the block's rows need two variants)
            e = min(hi, b + COLS)
            fam_rows = feats[b - lo : e - lo][routes[b - lo : e - lo] == fam]
            counts = [
                int(np.count_nonzero(v.holds(fam_rows))) if v.route == fam else -1 for v in VARIANTS
            ]
            v = VARIANTS[counts.index(max(counts))]
            extra = demote(I, G, np.array([b], np.int64), hi, v.name)
            blocks["columns"] = np.sort(np.concatenate((blocks["columns"], extra)))
            blocks[v.name] = np.sort(np.append(blocks[v.name], b))
    return blocks


def demote(
    I: np.ndarray, G: np.ndarray, starts: np.ndarray, hi: int, name: str | None, family: int = -1
) -> np.ndarray:
    """Send the rows of the given blocks that variant ``name`` cannot run to the reference kernel.

    The rows of the variant's family in the column blocks [starts[c], min(hi, starts[c] +
    COLS)) that have a feature it lacks get ``I[I_ROUTE] = ROUTE_COLUMNS``, so that its lanes
    skip them (a turbulent block that gave up, rerun on the general variant, sends its
    plunge rows there). With ``name`` None, every row of route ``family`` in the blocks (the
    horseshoe's turbulent blocks that gave up: no other lane variant runs them).

    Returns
    -------
    numpy.ndarray
        The rows demoted (int64, absolute, ascending).
    """
    v = next((v for v in VARIANTS if v.name == name), None)
    rows = []
    for b in np.asarray(starts, np.int64):
        e = min(hi, int(b) + COLS)
        if v is None:
            bad = I[I_ROUTE, b:e] == family
        else:
            bad = (I[I_ROUTE, b:e] == v.route) & ~v.holds(row_features(I, G, int(b), e))
        I[I_ROUTE, b:e][bad] = ROUTE_COLUMNS
        rows.append(np.flatnonzero(bad) + b)
    return np.concatenate(rows) if rows else np.zeros(0, np.int64)


def calm(I: np.ndarray, G: np.ndarray) -> bool:
    """Whether every row of the batch has no feature (the plain variant runs them all)."""
    return bool(np.all(row_features(I, G, 0, I.shape[1]) == 0))
