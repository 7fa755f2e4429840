"""Tests of stochsep.core.rng: SeedSequence re-implementation and xoshiro256** streams."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from stochsep.core.rng import (
    finish_stream_into,
    init_stream,
    mix_prefix_into,
    next_double,
    next_normal_pair,
    next_uint64,
    seed_words,
    seedsequence_state,
    xoshiro_state_from_words,
)
from stochsep.errors import InputError

MASK64 = (1 << 64) - 1

ENTROPIES = [0, 1, 42, 2**31 - 1, 2**32 - 1, 2**32, 2**32 + 17, 2**64 - 1, 2**64 + 5, 2**127 + 3]
SPAWNS = [(), (0,), (1,), (7,), (2**32 - 1,), (0, 0), (3, 9), (1, 2, 3), (5, 0, 2**31, 11)]


# ---------------------------------------------------------------- seed words / SeedSequence


@pytest.mark.parametrize("seed", ENTROPIES + [2**200 + 12345])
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


def _polar_reference(u: list[float]) -> tuple[tuple[float, float], int]:
    """Marsaglia polar method from a list of uniforms; returns the pair and uniforms used."""
    i = 0
    while True:
        a, b = 2 * u[i] - 1, 2 * u[i + 1] - 1
        i += 2
        s = a * a + b * b
        if 0 < s < 1:
            f = math.sqrt(-2 * math.log(s) / s)
            return (a * f, b * f), i


def test_next_normal_pair_is_polar_and_deterministic() -> None:
    n_rejected = 0
    for r in range(200):
        s = init_stream(seed_words(3), np.array([r], dtype=np.uint32))
        s_copy = s.copy()
        s_again = s.copy()
        z = next_normal_pair(s)
        assert next_normal_pair(s_again) == z
        uniforms = [next_double(s_copy) for _ in range(40)]
        ref, used = _polar_reference(uniforms)
        n_rejected += used // 2 - 1
        assert z == pytest.approx(ref, rel=1e-14, abs=1e-15)
        replay = init_stream(seed_words(3), np.array([r], dtype=np.uint32))
        for _ in range(used):
            next_double(replay)
        np.testing.assert_array_equal(s, replay)  # consumed exactly 2 uint64 per attempt
    assert n_rejected > 0  # the rejection branch was exercised


# ---------------------------------------------------------------- statistical moments


@njit
def _draw_uniform(state, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = next_double(state)
    return out


@njit
def _draw_normal(state, n_pairs):
    out = np.empty(2 * n_pairs)
    for i in range(n_pairs):
        a, b = next_normal_pair(state)
        out[2 * i] = a
        out[2 * i + 1] = b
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
    n_pairs = 1_000_000
    z = _draw_normal(init_stream(seed_words(77), np.array([5], dtype=np.uint32)), n_pairs)
    n = z.size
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
    # the two members of a pair are uncorrelated
    r12 = np.corrcoef(z[0::2], z[1::2])[0, 1]
    assert abs(r12) < 5 / math.sqrt(n_pairs)
    # tail probability P(|z| > 3) = 0.0026998
    p3 = np.mean(np.abs(z) > 3.0)
    p_true = math.erfc(3 / math.sqrt(2))
    assert abs(p3 - p_true) < 5 * math.sqrt(p_true * (1 - p_true) / n)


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
