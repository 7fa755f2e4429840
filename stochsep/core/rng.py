"""Reproducible, per-sample random streams usable inside numba kernels.

Every Monte Carlo sample draws its random numbers from its own stream, keyed like a
:class:`numpy.random.SeedSequence` by ``(study seed, spawn key)``. Building a Python
``SeedSequence`` per sample costs microseconds, so this module re-implements, bit for bit and in
numba, the part of it that matters:

``seedsequence_state(seed_words(seed), spawn_words, n)``
    equals ``np.random.SeedSequence(seed, spawn_key=spawn).generate_state(n, np.uint32)``.

The stream itself is xoshiro256** (Blackman & Vigna, https://prng.di.unimi.it/xoshiro256starstar.c)
whose 4 x uint64 state is ``generate_state(8, np.uint32)`` viewed as 4 little-endian uint64 words
(exactly what ``generate_state(4, np.uint64)`` returns). A state is a ``np.uint64`` array of
length 4 that the ``next_*`` functions mutate in place. Normal deviates come from a 256-layer
ziggurat (Marsaglia & Tsang 2000) on one xoshiro output each (:func:`normal_step`).

Assumptions
-----------
* Each element of a spawn key is ``< 2**32`` so that it is one uint32 word (numpy would split a
  larger element into several words; :func:`seedsequence_state` takes the words as given, so a
  caller with larger elements must split them itself, low word first).
* The SeedSequence pool size is numpy's default, 4 words.
"""

from __future__ import annotations

import operator

import numpy as np
from numba import njit

from stochsep.errors import InputError

__all__ = [
    "COLS",
    "POOL_SIZE",
    "ZIGGURAT_R",
    "ZIGGURAT_V",
    "finish_stream_into",
    "init_stream",
    "init_stream_into",
    "mix_prefix_into",
    "next_double",
    "next_normal",
    "next_uint64",
    "normal_step",
    "seed_words",
    "seedsequence_state",
    "streams_into_cols",
    "xoshiro_state_from_words",
    "xoshiro_step",
    "zig_fast",
    "ziggurat_tables",
]

#: Number of uint32 words in numpy's SeedSequence entropy pool (its default ``pool_size``).
POOL_SIZE = 4

# numpy/random/bit_generator.pyx constants (all arithmetic mod 2**32; done here in uint64 and
# masked, which keeps numba's integer typing unambiguous).
_M32 = np.uint64(0xFFFFFFFF)
_INIT_A = np.uint64(0x43B0D7E5)
_MULT_A = np.uint64(0x931E8875)
_INIT_B = np.uint64(0x8B51F9DD)
_MULT_B = np.uint64(0x58F38DED)
_MIX_MULT_L = np.uint64(0xCA01F9DD)
_MIX_MULT_R = np.uint64(0x4973F715)
_XSHIFT = np.uint64(16)
_SHIFT32 = np.uint64(32)

# xoshiro256** constants
_U5 = np.uint64(5)
_U9 = np.uint64(9)
_U7 = np.uint64(7)
_U57 = np.uint64(57)
_U17 = np.uint64(17)
_U45 = np.uint64(45)
_U19 = np.uint64(19)
_U11 = np.uint64(11)
_TWO_M53 = 1.0 / 9007199254740992.0  # 2**-53
_U8BITS = np.uint64(0xFF)
_U256 = np.uint64(256)
_U8 = np.uint64(8)
_U1 = np.uint64(1)
_U12 = np.uint64(12)
# Replacement state if a seed ever hashes to all zeros (xoshiro's one forbidden state);
# the words are splitmix64 outputs of 0, as the reference implementation recommends.
_NONZERO_STATE = (
    np.uint64(0xE220A8397B1DCDAF),
    np.uint64(0x6E789E6AA1B965F4),
    np.uint64(0x06C45D188009454F),
    np.uint64(0xF88BB8A8724C81EC),
)


def seed_words(seed: int) -> np.ndarray:
    """Coerce a non-negative integer seed into uint32 words, as numpy's SeedSequence does.

    Parameters
    ----------
    seed : int
        Study seed, ``>= 0``, of any size (Python int or numpy integer).

    Returns
    -------
    numpy.ndarray
        1-D ``uint32`` array, shape ``(max(1, ceil(bits/32)),)``: the little-endian 32-bit words
        of ``seed`` (least significant first); ``seed == 0`` gives ``[0]``. Identical to
        ``numpy.random.bit_generator._coerce_to_uint32_array(seed)``.

    Raises
    ------
    InputError
        If ``seed`` is not an integer or is negative.
    """
    if isinstance(seed, bool | np.bool_):
        raise InputError(f"seed must be a non-negative integer, got bool {seed!r}")
    try:
        n = operator.index(seed)
    except TypeError:
        raise InputError(
            f"seed must be a non-negative integer, got {seed!r} of type {type(seed).__name__}"
        ) from None
    if n < 0:
        raise InputError(f"seed must be a non-negative integer, got {n}")
    if n == 0:
        return np.zeros(1, dtype=np.uint32)
    words = []
    while n > 0:
        words.append(n & 0xFFFFFFFF)
        n >>= 32
    return np.array(words, dtype=np.uint32)


@njit(cache=True, inline="always")
def _hashmix_at(value, xc, mc):
    """NumPy's ``hashmix`` with its two hash constants given.

    The constants are xc before and mc after the constant's update. They depend on the call's
    position only, not on the data, which is what lets :func:`streams_into_cols` hoist them out
    of its loop over the streams.
    """
    value = (value ^ xc) & _M32
    value = (value * mc) & _M32
    return value ^ (value >> _XSHIFT)


@njit(cache=True)
def _hashmix(value, hash_const):
    """NumPy's ``hashmix``: returns (mixed value, updated hash constant), both < 2**32."""
    mc = (hash_const * _MULT_A) & _M32
    return _hashmix_at(value, hash_const, mc), mc


@njit(cache=True, inline="always")
def _state_word(a, b, hb):
    """Two generate_state words from pool words a, b (hash constant hb) as one uint64.

    Low word first; returns it and the updated hash constant.
    """
    m = (hb * _MULT_B) & _M32
    lo = _hashmix_at(a, hb, m)
    hb = m
    m = (hb * _MULT_B) & _M32
    hi = _hashmix_at(b, hb, m)
    return lo | (hi << _SHIFT32), m


@njit(cache=True, inline="always")
def _mix(x, y):
    """NumPy's ``mix``: ``(MIX_MULT_L*x - MIX_MULT_R*y) mod 2**32`` then xorshift."""
    result = ((_MIX_MULT_L * x) - (_MIX_MULT_R * y)) & _M32  # uint64 wraps mod 2**64
    result ^= result >> _XSHIFT
    return result


@njit(cache=True)
def seedsequence_state(entropy_words, spawn_words, n_words):
    """Bit-exact ``SeedSequence(entropy, spawn_key=spawn).generate_state(n_words, np.uint32)``.

    Parameters
    ----------
    entropy_words : numpy.ndarray
        ``uint32[:]``, the run entropy as words (e.g. :func:`seed_words` of the study seed).
    spawn_words : numpy.ndarray
        ``uint32[:]``, the spawn key, one word per element (each element must be ``< 2**32``);
        may be empty.
    n_words : int
        Number of uint32 words to generate.

    Returns
    -------
    numpy.ndarray
        ``uint32[n_words]``.

    Notes
    -----
    As numpy does, when the spawn key is non-empty the run entropy is zero-padded to the pool
    size (4 words) before the spawn words are appended; the assembled entropy is hashed into a
    4-word pool (``mix_entropy``) from which ``generate_state`` draws, cycling over the pool.
    """
    pool = np.zeros(POOL_SIZE, dtype=np.uint64)
    _mix_entropy_into(entropy_words, spawn_words, pool)

    # generate_state
    out = np.empty(n_words, dtype=np.uint32)
    hash_b = _INIT_B
    for i_dst in range(n_words):
        data_val = pool[i_dst % POOL_SIZE]
        data_val = (data_val ^ hash_b) & _M32
        hash_b = (hash_b * _MULT_B) & _M32
        data_val = (data_val * hash_b) & _M32
        data_val ^= data_val >> _XSHIFT
        out[i_dst] = np.uint32(data_val)
    return out


@njit(cache=True)
def xoshiro_state_from_words(words):
    """Build a xoshiro256** state from 8 uint32 words (little-endian pairs, low word first).

    Parameters
    ----------
    words : numpy.ndarray
        ``uint32[8]``, e.g. ``seedsequence_state(entropy, spawn, 8)``.

    Returns
    -------
    numpy.ndarray
        ``uint64[4]``, equal to ``words.view(np.uint64)``; the all-zero state (invalid for
        xoshiro) is replaced by a fixed non-zero one.
    """
    state = np.empty(4, dtype=np.uint64)
    any_nonzero = False
    for i in range(4):
        lo = np.uint64(words[2 * i])
        hi = np.uint64(words[2 * i + 1])
        state[i] = lo | (hi << _SHIFT32)
        if state[i] != np.uint64(0):
            any_nonzero = True
    if not any_nonzero:
        for i in range(4):
            state[i] = _NONZERO_STATE[i]
    return state


@njit(cache=True)
def init_stream(entropy_words, spawn_words):
    """xoshiro256** state of the stream keyed by ``(entropy, spawn key)``.

    Parameters
    ----------
    entropy_words : numpy.ndarray
        ``uint32[:]`` run entropy (see :func:`seed_words`).
    spawn_words : numpy.ndarray
        ``uint32[:]`` spawn key, one word per element.

    Returns
    -------
    numpy.ndarray
        ``uint64[4]`` = ``SeedSequence(entropy, spawn_key).generate_state(4, np.uint64)``
        (with the all-zero guard of :func:`xoshiro_state_from_words`).
    """
    return xoshiro_state_from_words(seedsequence_state(entropy_words, spawn_words, 8))


@njit(cache=True, inline="always")
def _rotl(x, k, k_comp):
    return (x << k) | (x >> k_comp)


@njit(cache=True, inline="always")
def xoshiro_step(s0, s1, s2, s3):
    """One xoshiro256** step on a state held in four uint64 locals.

    Returns ``(output, s0, s1, s2, s3)``. Generators that draw many numbers in a row keep the
    state in locals (registers) this way instead of in an array that every draw loads and
    stores (and that the compiler must assume other stores may alias).
    """
    result = _rotl(s1 * _U5, _U7, _U57) * _U9
    t = s1 << _U17
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, _U45, _U19)
    return result, s0, s1, s2, s3


@njit(cache=True)
def next_uint64(state):
    """Next xoshiro256** output; advances ``state`` (``uint64[4]``) in place.

    Returns
    -------
    numpy.uint64
        Uniform on ``[0, 2**64)``.
    """
    result, state[0], state[1], state[2], state[3] = xoshiro_step(
        state[0], state[1], state[2], state[3]
    )
    return result


@njit(cache=True)
def next_double(state):
    """Uniform double on ``[0, 1)`` with 53 random bits: ``(next_uint64 >> 11) * 2**-53``."""
    return float(next_uint64(state) >> _U11) * _TWO_M53


#: Ziggurat with 256 layers: the base layer's right edge r and the common layer area v (the
#: area under exp(-x²/2), x >= 0, is cut into 256 pieces of area v: 255 rectangles and a base
#: rectangle with the tail beyond r). Marsaglia & Tsang, J. Stat. Softw. 5(8), 2000.
ZIGGURAT_R = 3.6541528853610088
ZIGGURAT_V = 4.92867323399e-3


def ziggurat_tables(r: float = ZIGGURAT_R, v: float = ZIGGURAT_V) -> tuple[np.ndarray, ...]:
    """Tables of the 256-layer ziggurat for a 52-bit magnitude.

    Layer i (1..255) is the rectangle of width ``x_i`` between the heights ``f(x_i)`` and
    ``f(x_{i-1})``, ``f(x) = exp(-x²/2)``, ``x_255 = r``, ``x_0 = 0``, each of area v; layer 0
    is the base rectangle of height ``f(r)`` and width ``v / f(r)`` (it carries the tail).

    Returns
    -------
    k : numpy.ndarray
        ``uint64[256]``: a 52-bit magnitude ``m`` in layer i is accepted at once when
        ``m < k[i]`` (the point lies under the curve for certain): ``k[i] = 2**52 x_{i-1} / x_i``,
        ``k[0] = 2**52 r f(r) / v``, ``k[1] = 0``.
    w : numpy.ndarray
        ``float64[256]``: ``x = m w[i]`` maps the magnitude onto the layer, ``w[i] = x_i / 2**52``
        (``w[0] = v / f(r) / 2**52``).
    f : numpy.ndarray
        ``float64[256]``: ``f[i] = f(x_i)`` (``f[0] = 1``).
    """
    m = 2.0**52
    k = np.zeros(256, np.uint64)
    w = np.zeros(256)
    f = np.zeros(256)
    dn = r
    tn = r
    q = v / np.exp(-0.5 * dn * dn)
    k[0] = np.uint64((dn / q) * m)
    k[1] = 0
    w[0] = q / m
    w[255] = dn / m
    f[0] = 1.0
    f[255] = np.exp(-0.5 * dn * dn)
    for i in range(254, 0, -1):
        dn = np.sqrt(-2.0 * np.log(v / dn + np.exp(-0.5 * dn * dn)))
        k[i + 1] = np.uint64((dn / tn) * m)
        tn = dn
        f[i] = np.exp(-0.5 * dn * dn)
        w[i] = dn / m
    return k, w, f


_ZIG_K, _ZIG_W, _ZIG_F = ziggurat_tables()
_ZIG_RINV = 1.0 / ZIGGURAT_R


@njit(cache=True, inline="always")
def normal_step(s0, s1, s2, s3):
    """One standard normal deviate by the ziggurat, on a xoshiro256** state in four uint64 locals.

    See :func:`xoshiro_step`. Returns ``(z, s0, s1, s2, s3)``.

    One output ``o`` gives the layer ``i = o & 0xFF``, the sign (bit 8) and a 52-bit magnitude
    ``m = o >> 12``; ``z = ±m w[i]`` is returned at once when ``m < k[i]`` (98.8 % of draws, one
    uint64 consumed). Otherwise :func:`_normal_slow` decides with further outputs (the wedge
    test, or Marsaglia's tail method for layer 0). Exact in distribution up to the 52-bit
    resolution; no transcendental function on the fast path.
    """
    o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
    x, accepted = zig_fast(o)
    if not accepted:
        x, s0, s1, s2, s3 = _normal_slow(x, np.intp(o & _U8BITS), (o & _U256) != 0, s0, s1, s2, s3)
    return x, s0, s1, s2, s3


@njit(cache=True, inline="always")
def zig_fast(o):
    """The ziggurat's fast path on one xoshiro output o: ``(x, accepted)``.

    ``x = ±m w[i]`` (layer ``i = o & 0xFF``, sign bit 8, magnitude ``m = o >> 12``), accepted
    when ``m < k[i]``; otherwise :func:`_normal_slow` decides from x. Branch-free, so that a
    loop over many streams' outputs vectorises (:func:`stochsep.core.gusts.gust_cols_fill`).
    """
    i = np.intp(o & _U8BITS)
    m = o >> _U12
    # the sign as an integer factor, not a branch (a random branch mispredicts half the time:
    # it cost 4 ns a deviate); (-m) w equals -(m w) exactly, so the deviates are the same
    sign = np.int64(1) - np.int64(2) * np.int64((o >> _U8) & _U1)
    return float(np.int64(m) * sign) * _ZIG_W[i], m < _ZIG_K[i]


@njit(cache=True)
def _normal_slow(x, i, neg, s0, s1, s2, s3):
    """The ziggurat's rare branch for a rejected fast draw ``x`` in layer ``i``.

    Out of line: scalar arguments only, so the call is cheap. Returns ``(z, s0, s1, s2, s3)``.
    """
    while True:
        if i == 0:
            # tail beyond r: x = r + e1 / r with e1, e2 ~ Exp(1), accepted when 2 e2 > (e1 / r)²
            while True:
                o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
                xx = -_ZIG_RINV * np.log1p(-(float(o >> _U11) * _TWO_M53))
                o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
                yy = -np.log1p(-(float(o >> _U11) * _TWO_M53))
                if yy + yy > xx * xx:
                    z = ZIGGURAT_R + xx
                    return (-z if neg else z), s0, s1, s2, s3
        # wedge: accept when a uniform height in layer i falls under the curve at x
        o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
        y = _ZIG_F[i] + (float(o >> _U11) * _TWO_M53) * (_ZIG_F[i - 1] - _ZIG_F[i])
        if y < np.exp(-0.5 * x * x):
            return x, s0, s1, s2, s3
        # rejected: a fresh draw
        o, s0, s1, s2, s3 = xoshiro_step(s0, s1, s2, s3)
        i = np.intp(o & _U8BITS)
        neg = (o & _U256) != 0
        m = o >> _U12
        x = float(np.int64(m)) * _ZIG_W[i]
        x = -x if neg else x
        if m < _ZIG_K[i]:
            return x, s0, s1, s2, s3


@njit(cache=True, inline="always")
def next_normal(state):
    """One standard normal deviate (:func:`normal_step`); advances ``state`` (``uint64[4]``)."""
    z, state[0], state[1], state[2], state[3] = normal_step(state[0], state[1], state[2], state[3])
    return z


@njit(cache=True, inline="always")
def _assembled_word(entropy_words, spawn_words, n_run, i):
    """Word i of SeedSequence's assembled entropy (run entropy padded to n_run, then spawn)."""
    if i < entropy_words.shape[0]:
        return np.uint64(entropy_words[i])
    if i < n_run:
        return np.uint64(0)
    return np.uint64(spawn_words[i - n_run])


@njit(cache=True, inline="always")
def _n_run(entropy_words, spawn_words):
    """Length of the run entropy in the assembled entropy.

    Padded to the pool size when a spawn key is present.
    """
    n_ent = entropy_words.shape[0]
    if spawn_words.shape[0] > 0 and n_ent < POOL_SIZE:
        return POOL_SIZE
    return n_ent


@njit(cache=True, inline="always")
def mix_prefix_into(entropy_words, spawn_words, n_prefix, pool):
    """NumPy's ``SeedSequence.mix_entropy`` up to and including spawn word ``n_prefix - 1``.

    Hashes the run entropy and the first ``n_prefix`` spawn words into ``pool[0:4]`` and
    returns the running hash constant; :func:`finish_stream_into` continues from there. Words
    shared by many streams (the study seed and the study's own key words) can so be hashed once.
    """
    n_spawn = spawn_words.shape[0]
    n_run = _n_run(entropy_words, spawn_words)
    n_tot = n_run + n_spawn
    hash_const = _INIT_A
    for i in range(POOL_SIZE):
        val = _assembled_word(entropy_words, spawn_words, n_run, i) if i < n_tot else np.uint64(0)
        pool[i], hash_const = _hashmix(val, hash_const)
    for i_src in range(POOL_SIZE):
        for i_dst in range(POOL_SIZE):
            if i_src != i_dst:
                h, hash_const = _hashmix(pool[i_src], hash_const)
                pool[i_dst] = _mix(pool[i_dst], h)
    return _mix_words_into(
        entropy_words, spawn_words, POOL_SIZE, n_run + n_prefix, pool, hash_const
    )


@njit(cache=True, inline="always")
def _mix_words_into(entropy_words, spawn_words, lo, hi, pool, hash_const):
    """mix_entropy's tail loop over assembled words [lo, hi) (lo >= POOL_SIZE)."""
    n_run = _n_run(entropy_words, spawn_words)
    for i_src in range(max(lo, POOL_SIZE), hi):
        w = _assembled_word(entropy_words, spawn_words, n_run, i_src)
        for i_dst in range(POOL_SIZE):
            h, hash_const = _hashmix(w, hash_const)
            pool[i_dst] = _mix(pool[i_dst], h)
    return hash_const


@njit(cache=True, inline="always")
def _mix_entropy_into(entropy_words, spawn_words, pool):
    """NumPy's ``SeedSequence.mix_entropy``: hash the assembled entropy into ``pool[0:4]``.

    The assembled entropy is the run entropy (zero-padded to the pool size when a spawn key is
    present) followed by the spawn words; nothing is allocated.
    """
    mix_prefix_into(entropy_words, spawn_words, spawn_words.shape[0], pool)


@njit(cache=True, inline="always")
def _state_from_pool_into(pool, state):
    """SeedSequence ``generate_state(8, uint32)`` from the mixed pool, as a xoshiro256** state.

    Little-endian word pairs, with :func:`init_stream`'s all-zero guard.
    """
    hash_b = _INIT_B
    any_nonzero = False
    for j in range(4):
        word, hash_b = _state_word(pool[(2 * j) % POOL_SIZE], pool[(2 * j + 1) % POOL_SIZE], hash_b)
        state[j] = word
        if word != np.uint64(0):
            any_nonzero = True
    if not any_nonzero:
        for j in range(4):
            state[j] = _NONZERO_STATE[j]


@njit(cache=True, inline="always")
def finish_stream_into(entropy_words, spawn_words, n_prefix, pool, hash_const, state):
    """Complete :func:`init_stream_into` from a pool and hash constant of :func:`mix_prefix_into`.

    The pool and hash constant are those that :func:`mix_prefix_into` returned for the same run
    entropy and the same first ``n_prefix`` spawn words: hash the remaining spawn words into
    ``pool`` (overwritten) and write the stream's xoshiro256** state into ``state``.
    Bit-identical to ``init_stream_into``.
    """
    n_run = _n_run(entropy_words, spawn_words)
    _mix_words_into(
        entropy_words, spawn_words, n_run + n_prefix, n_run + spawn_words.shape[0], pool, hash_const
    )
    _state_from_pool_into(pool, state)


@njit(cache=True, inline="always")
def init_stream_into(entropy_words, spawn_words, pool, state):
    """Allocation-free :func:`init_stream`: writes the stream's xoshiro256** state into ``state``.

    Bit-identical to ``init_stream(entropy_words, spawn_words)`` (the same SeedSequence
    ``mix_entropy`` / ``generate_state(8, uint32)`` arithmetic and the same all-zero guard) but
    it allocates nothing, which matters when a kernel starts a stream per trajectory.

    Parameters
    ----------
    entropy_words, spawn_words : numpy.ndarray
        As for :func:`init_stream`.
    pool : numpy.ndarray
        ``uint64[>= 4]`` scratch (overwritten).
    state : numpy.ndarray
        ``uint64[>= 4]``; receives the state.
    """
    _mix_entropy_into(entropy_words, spawn_words, pool)
    _state_from_pool_into(pool, state)


#: Column stride of the column-block generators (:func:`streams_into_cols` here,
#: :func:`stochsep.core.gusts.gust_cols_fill`): row q of a flat block holds column j at
#: ``q * COLS + j``. A compile-time stride is what lets their loops over the columns vectorise
#: (the accesses of different rows are then provably apart); a block holds at most COLS columns.
COLS = 128


@njit(cache=True, inline="always")
def _mix_word4(a0, a1, a2, a3, w, hc):
    """mix_entropy's step for one assembled word w into the pool (a0..a3), hash constant hc."""
    m = (hc * _MULT_A) & _M32
    a0 = _mix(a0, _hashmix_at(w, hc, m))
    hc = m
    m = (hc * _MULT_A) & _M32
    a1 = _mix(a1, _hashmix_at(w, hc, m))
    hc = m
    m = (hc * _MULT_A) & _M32
    a2 = _mix(a2, _hashmix_at(w, hc, m))
    hc = m
    m = (hc * _MULT_A) & _M32
    a3 = _mix(a3, _hashmix_at(w, hc, m))
    return a0, a1, a2, a3, m


@njit(cache=True, error_model="numpy")
def _streams_cols_finish(U, n, p0, p1, p2, p3, hc0):
    """The per-column part of :func:`streams_into_cols`: columns 0..n-1, one lane per column.

    The loop body depends on the column only through its spawn words (rows 4-7 of U): the pool
    (p0..p3) and hash constant hc0 after the run entropy are common to all columns, and the
    hash constants are the same sequence for every column (LLVM hoists them out of the loop).
    """
    for j in range(n):
        a0 = p0
        a1 = p1
        a2 = p2
        a3 = p3
        hc = hc0
        a0, a1, a2, a3, hc = _mix_word4(a0, a1, a2, a3, U[4 * COLS + j], hc)
        a0, a1, a2, a3, hc = _mix_word4(a0, a1, a2, a3, U[5 * COLS + j], hc)
        a0, a1, a2, a3, hc = _mix_word4(a0, a1, a2, a3, U[6 * COLS + j], hc)
        a0, a1, a2, a3, hc = _mix_word4(a0, a1, a2, a3, U[7 * COLS + j], hc)
        # generate_state(8, uint32): pool words 0, 1, 2, 3, 0, 1, 2, 3 (cycling)
        s0, hb = _state_word(a0, a1, _INIT_B)
        s1, hb = _state_word(a2, a3, hb)
        s2, hb = _state_word(a0, a1, hb)
        s3, hb = _state_word(a2, a3, hb)
        zero = (s0 | s1 | s2 | s3) == np.uint64(0)
        U[j] = _NONZERO_STATE[0] if zero else s0
        U[COLS + j] = _NONZERO_STATE[1] if zero else s1
        U[2 * COLS + j] = _NONZERO_STATE[2] if zero else s2
        U[3 * COLS + j] = _NONZERO_STATE[3] if zero else s3


@njit(cache=True, error_model="numpy")
def streams_into_cols(entropy_words, keys, cols, n, U):
    """The xoshiro256** states of the streams keyed by the 4-word spawn keys ``keys[:, cols[c]]``.

    For ``c`` in ``[0, n)``, in column c of a block of at most :data:`COLS` columns, SIMD across
    them.

    Bit-identical to :func:`init_stream_into` of ``(entropy_words, keys[:, cols[c]])`` for
    every column. The run entropy is hashed once; the four spawn words and generate_state are done in
    one vectorised loop over the columns (about 10 ns a stream, against about 140 ns for
    :func:`init_stream_into` called stream by stream).

    Parameters
    ----------
    entropy_words : numpy.ndarray
        ``uint32[:]`` run entropy (see :func:`seed_words`).
    keys : numpy.ndarray
        ``int64[4, :]``, the spawn key words (each in ``[0, 2**32)``).
    cols : numpy.ndarray
        ``int64[>= n]``: the block's column c holds the stream of key ``keys[:, cols[c]]``.
    n : int
        Columns, ``<= COLS``.
    U : numpy.ndarray
        ``uint64[>= 8 * COLS]`` flat block: rows 0-3 receive the state words of column c (row
        q at ``q * COLS + c``); rows 4-7 are overwritten (the keys).
    """
    for c in range(n):
        for q in range(4):
            U[(4 + q) * COLS + c] = np.uint64(np.uint32(keys[q, cols[c]]))
    spawn = np.zeros(4, np.uint32)  # (only its length matters: the entropy is padded to 4)
    pool = np.zeros(POOL_SIZE, np.uint64)
    hc = mix_prefix_into(entropy_words, spawn, 0, pool)
    _streams_cols_finish(U, n, pool[0], pool[1], pool[2], pool[3], hc)
