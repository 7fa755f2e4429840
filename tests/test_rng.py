"""Tests of stochsep.core.rng: SeedSequence re-implementation and xoshiro256** streams."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from numba import njit

from stochsep.core.rng import (
    ZIGGURAT_R,
    ZIGGURAT_V,
    finish_stream_into,
    init_stream,
    mix_prefix_into,
    next_double,
    next_normal,
    next_uint64,
    seed_words,
    seedsequence_state,
    xoshiro_state_from_words,
    ziggurat_tables,
)
from stochsep.errors import InputError

MASK64 = (1 << 64) - 1

ENTROPIES = [0, 1, 42, 2**31 - 1, 2**32 - 1, 2**32, 2**32 + 17, 2**64 - 1, 2**64 + 5, 2**127 + 3]
SPAWNS = [(), (0,), (1,), (7,), (2**32 - 1,), (0, 0), (3, 9), (1, 2, 3), (5, 0, 2**31, 11)]


# ---------------------------------------------------------------- seed words / SeedSequence


@pytest.mark.parametrize("seed", [*ENTROPIES, 2**200 + 12345])
def test_seed_words_little_endian_and_numpy(seed: int) -> None:
    words = seed_words(seed)
    assert words.dtype == np.uint32
    # independent little-endian reconstruction
    assert sum(int(w) << (32 * i) for i, w in enumerate(words)) == seed
    assert len(words) == max(1, math.ceil(seed.bit_length() / 32))
    from numpy.random.bit_generator import _coerce_to_uint32_array

    np.testing.assert_array_equal(words, _coerce_to_uint32_array(seed))


@pytest.mark.parametrize("bad", [-1, 1.5, "3", None, True])
def test_seed_words_rejects(bad: object) -> None:
    with pytest.raises(InputError, match="seed"):
        seed_words(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize("entropy", ENTROPIES)
@pytest.mark.parametrize("spawn", SPAWNS)
def test_seedsequence_state_bit_exact(entropy: int, spawn: tuple[int, ...]) -> None:
    for n_words in (1, 4, 8, 13):
        ours = seedsequence_state(seed_words(entropy), np.array(spawn, dtype=np.uint32), n_words)
        ref = np.random.SeedSequence(entropy, spawn_key=spawn).generate_state(n_words, np.uint32)
        assert ours.dtype == np.uint32
        np.testing.assert_array_equal(ours, ref)


def test_seedsequence_state_random_combinations() -> None:
    gen = np.random.default_rng(20240611)
    for _ in range(300):
        entropy = int(gen.integers(0, 2**63)) << int(gen.integers(0, 70))
        spawn = tuple(int(s) for s in gen.integers(0, 2**32, size=int(gen.integers(0, 5))))
        ours = seedsequence_state(seed_words(entropy), np.array(spawn, dtype=np.uint32), 8)
        ref = np.random.SeedSequence(entropy, spawn_key=spawn).generate_state(8, np.uint32)
        np.testing.assert_array_equal(ours, ref, err_msg=f"{entropy=} {spawn=}")


def test_init_stream_is_uint64_view() -> None:
    for entropy, spawn in [(0, ()), (12345, (3,)), (2**40 + 1, (1, 2)), (7, (0, 1, 2, 3))]:
        state = init_stream(seed_words(entropy), np.array(spawn, dtype=np.uint32))
        ref = np.random.SeedSequence(entropy, spawn_key=spawn).generate_state(4, np.uint64)
        assert state.dtype == np.uint64
        np.testing.assert_array_equal(state, ref)


def test_all_zero_state_guard() -> None:
    state = xoshiro_state_from_words(np.zeros(8, dtype=np.uint32))
    assert np.any(state != 0)
    words = np.arange(1, 9, dtype=np.uint32)
    np.testing.assert_array_equal(xoshiro_state_from_words(words), words.view(np.uint64))


# ---------------------------------------------------------------- xoshiro256** reference


def _rotl(x: int, k: int) -> int:
    return ((x << k) | (x >> (64 - k))) & MASK64


def _xoshiro256ss_reference(s: list[int], n: int) -> list[int]:
    """Published algorithm (https://prng.di.unimi.it/xoshiro256starstar.c) in pure Python."""
    s = list(s)
    out = []
    for _ in range(n):
        result = (_rotl((s[1] * 5) & MASK64, 7) * 9) & MASK64
        t = (s[1] << 17) & MASK64
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        out.append(result)
    return out


@pytest.mark.parametrize(
    "start",
    [
        [1, 2, 3, 4],
        [0x0123456789ABCDEF, 0xFEDCBA9876543210, 0xDEADBEEFCAFEF00D, 0x1],
        [int(w) for w in np.random.SeedSequence(99).generate_state(4, np.uint64)],
    ],
)
def test_xoshiro_matches_reference(start: list[int]) -> None:
    state = np.array(start, dtype=np.uint64)
    ours = [int(next_uint64(state)) for _ in range(64)]
    assert ours == _xoshiro256ss_reference(start, 64)
    # known first outputs for state (1, 2, 3, 4): rotl(2*5, 7)*9 = 11520, then 0, 1509978240
    if start == [1, 2, 3, 4]:
        assert ours[:3] == [11520, 0, 1509978240]


def test_next_double_is_53_bit_top_of_uint64() -> None:
    s1 = np.array([5, 6, 7, 8], dtype=np.uint64)
    s2 = s1.copy()
    for _ in range(100):
        x = next_double(s1)
        u = int(next_uint64(s2))
        assert x == (u >> 11) * 2.0**-53
        assert 0.0 <= x < 1.0


def test_ziggurat_tables_cut_equal_areas() -> None:
    """The ziggurat tables cover the area under exp(-x²/2), x >= 0, in 256 equal pieces.

    Every layer has area v and so has the base (rectangle plus tail); the layers stack up to
    f(0) = 1.
    """
    k, w, f = ziggurat_tables()
    m = 2.0**52
    x = w * m  # x_i = right edge of layer i (x_0 is the base's pseudo-width v / f(r))
    r = ZIGGURAT_R
    assert x[255] == r
    # layers 1..255: width x_i, height f(x_{i-1}) - f(x_i), with x_0 = 0 for the top layer
    edges = np.concatenate([[0.0], x[1:]])
    fx = np.exp(-0.5 * edges**2)
    np.testing.assert_allclose(f[1:], fx[1:], rtol=1e-15)
    areas = x[1:] * (fx[:-1] - fx[1:])
    np.testing.assert_allclose(areas, ZIGGURAT_V, rtol=1e-8)
    # base: rectangle r f(r) plus the tail integral sqrt(pi/2) erfc(r/sqrt 2)
    base = r * math.exp(-0.5 * r * r) + math.sqrt(math.pi / 2) * math.erfc(r / math.sqrt(2))
    assert base == pytest.approx(ZIGGURAT_V, rel=1e-9)
    # the 256 pieces cover the half-Gaussian area sqrt(pi / 2): 99.3 % of draws are kept
    assert 0.99 < math.sqrt(math.pi / 2) / (256 * ZIGGURAT_V) < 1.0
    # immediate acceptance: m < k_i  <=>  m w_i < x_{i-1} (the part of layer i under the curve)
    np.testing.assert_allclose(k[2:].astype(float) / m, x[1:-1] / x[2:], rtol=1e-15, atol=2.0**-52)
    assert k[1] == 0
    assert k[0] / m == pytest.approx(r / x[0], rel=1e-15)


@njit
def _normal_and_outputs(state, n):
    """Draw n deviates; and the uint64 outputs of a stream copy, for the consumption check."""
    copy = state.copy()
    z = np.empty(n)
    for i in range(n):
        z[i] = next_normal(state)
    o = np.empty(n, np.uint64)
    for i in range(n):
        o[i] = next_uint64(copy)
    return z, o


def test_ziggurat_fast_path_is_one_output_per_deviate() -> None:
    """Fast draws are ±(o >> 12) w[o & 255], sign from bit 8, one uint64 each.

    A rejected draw consumes more (checked by where the streams part).
    """
    k, w, _f = ziggurat_tables()
    for r in range(20):
        s = init_stream(seed_words(3), np.array([r], dtype=np.uint32))
        z, o = _normal_and_outputs(s.copy(), 40)
        for j in range(40):
            i, mag = int(o[j]) & 0xFF, int(o[j]) >> 12
            if mag >= int(k[i]):  # the slow branch: the streams no longer line up
                break
            expect = mag * w[i] * (-1.0 if int(o[j]) & 0x100 else 1.0)
            assert z[j] == expect
        s1, s2 = s.copy(), s.copy()
        assert next_normal(s1) == next_normal(s2)  # deterministic
        np.testing.assert_array_equal(s1, s2)


# ---------------------------------------------------------------- statistical moments


@njit
def _draw_uniform(state, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = next_double(state)
    return out


@njit
def _draw_normal(state, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = next_normal(state)
    return out


def test_uniform_moments() -> None:
    n = 2_000_000
    x = _draw_uniform(init_stream(seed_words(2024), np.array([0], dtype=np.uint32)), n)
    assert x.min() >= 0.0 and x.max() < 1.0
    # CLT: se(mean) = sqrt(1/12 / n); se(var) = sqrt((mu4 - sigma^4)/n), mu4 = 1/80
    se_mean = math.sqrt(1.0 / 12.0 / n)
    se_var = math.sqrt((1.0 / 80.0 - 1.0 / 144.0) / n)
    assert abs(x.mean() - 0.5) < 5 * se_mean
    assert abs(x.var() - 1.0 / 12.0) < 5 * se_var
    # lag-1 serial correlation ~ N(0, 1/n)
    xc = x - x.mean()
    rho1 = np.dot(xc[:-1], xc[1:]) / np.dot(xc, xc)
    assert abs(rho1) < 5 / math.sqrt(n)


def test_normal_moments() -> None:
    n = 2_000_000
    z = _draw_normal(init_stream(seed_words(77), np.array([5], dtype=np.uint32)), n)
    m = z.mean()
    var = z.var()
    skew = np.mean((z - m) ** 3) / var**1.5
    exkurt = np.mean((z - m) ** 4) / var**2 - 3.0
    # CLT standard errors for N(0, 1): mean 1/sqrt(n), var sqrt(2/n), skew sqrt(6/n),
    # excess kurtosis sqrt(24/n)
    assert abs(m) < 5 / math.sqrt(n)
    assert abs(var - 1.0) < 5 * math.sqrt(2 / n)
    assert abs(skew) < 5 * math.sqrt(6 / n)
    assert abs(exkurt) < 5 * math.sqrt(24 / n)
    # successive deviates are uncorrelated
    r12 = np.corrcoef(z[:-1], z[1:])[0, 1]
    assert abs(r12) < 5 / math.sqrt(n)


def test_normal_distribution_against_the_exact_cdf() -> None:
    """Kolmogorov-Smirnov and bin probabilities of 2e6 deviates against Phi.

    Kolmogorov-Smirnov over 2e6 deviates, bin probabilities in the wedges, the base layer and
    the tail (beyond r = 3.654) against Phi: a wrong table or branch shows up here.
    """
    n = 2_000_000
    z = _draw_normal(init_stream(seed_words(78), np.array([1], dtype=np.uint32)), n)
    zs = np.sort(z)
    cdf = 0.5 * np.array([math.erfc(-v / math.sqrt(2)) for v in zs[:: n // 20000]])
    emp = (np.arange(n)[:: n // 20000] + 0.5) / n
    assert np.max(np.abs(emp - cdf)) < 1.63 / math.sqrt(n) * 1.5  # KS, well beyond 1 %
    # bin counts in |z|: narrow bins near 0 (the top, wedge-only layer), a middle band, the
    # edge of the base layer and the tail
    edges = [0.0, 0.05, 0.2152, 1.0, 2.0, 3.0, 3.5, ZIGGURAT_R, 4.0, 4.5, np.inf]
    for lo, hi in itertools.pairwise(edges):
        p = math.erfc(lo / math.sqrt(2)) - (math.erfc(hi / math.sqrt(2)) if hi < np.inf else 0.0)
        c = np.count_nonzero((np.abs(z) >= lo) & (np.abs(z) < hi))
        se = math.sqrt(n * p * (1 - p))
        assert abs(c - n * p) < 5 * se + 1, (lo, hi, c, n * p)
    # both signs alike in the tail
    assert abs(
        np.count_nonzero(z > ZIGGURAT_R) - np.count_nonzero(z < -ZIGGURAT_R)
    ) < 5 * math.sqrt(n * math.erfc(ZIGGURAT_R / math.sqrt(2)))


@njit
def _prefix_then_finish(entropy, spawn, n_prefix):
    pool = np.zeros(4, np.uint64)
    state = np.zeros(4, np.uint64)
    hc = mix_prefix_into(entropy, spawn, n_prefix, pool)
    finish_stream_into(entropy, spawn, n_prefix, pool, hc, state)
    return state


@pytest.mark.parametrize("entropy", [0, 2024, 2**32 + 17, 2**127 + 3, 2**200 + 5])
@pytest.mark.parametrize("spawn", [(), (7,), (7, 1), (5, 0, 2**31, 11), (1, 2, 3, 4, 5)])
def test_prefix_then_finish_equals_init_stream(entropy, spawn):
    """Hashing a shared key prefix once (the lane kernel's cache) gives the same stream."""
    w = seed_words(entropy)
    s = np.array(spawn, dtype=np.uint32)
    for n_prefix in range(len(spawn) + 1):
        np.testing.assert_array_equal(_prefix_then_finish(w, s, n_prefix), init_stream(w, s))


def test_streams_into_cols_equals_init_stream_per_column():
    """The column-block keying gives every column the stream that init_stream gives its spawn key.

    The keying is SIMD across columns, the entropy hashed once; this holds for any block range.
    """
    from stochsep.core.rng import COLS, streams_into_cols

    rng = np.random.default_rng(5)
    keys = rng.integers(0, 2**32, (4, 300)).astype(np.int64)
    keys[:, 0] = 0
    keys[:, 1] = 2**32 - 1
    keys[:, 2] = [7, 0, 2**31, 11]
    U = np.zeros(8 * COLS, np.uint64)
    for seed in (0, 20021, 2**32 + 17, 2**200 + 5):
        w = seed_words(seed)
        for lo, hi in ((0, 128), (128, 129), (129, 257), (250, 300), (7, 7)):
            cols = rng.permutation(np.arange(lo, hi))
            U[:] = 0
            streams_into_cols(w, keys, cols, hi - lo, U)
            for c, i in enumerate(cols):
                got = U[np.arange(4) * COLS + c]
                np.testing.assert_array_equal(got, init_stream(w, keys[:, i].astype(np.uint32)))
