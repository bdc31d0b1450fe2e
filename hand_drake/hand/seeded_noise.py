"""Seeded Gaussian noise per sample, cheaply: the numbers of
``numpy.random.default_rng([seed, k]).normal(0, σ, n)`` without building a generator for
every sample k.

The primary sensors draw their noise of sample k from a generator seeded with
(seed, k), so that a run repeats exactly and a cloned context reads the same. Building
that generator (numpy's ``SeedSequence`` hashing the seed words, then a ``PCG64`` and a
``Generator``) costs ≈ 20–40 µs, twice per servo period. :class:`SeededNormal` gives the
same draws bit for bit: it hashes a block of sample indices at once with numpy's
``SeedSequence`` algorithm in vectorised uint32 arithmetic (mixing the entropy words into
a pool of four, then generating the four 64-bit words that seed ``PCG64``), seeds one
reused ``PCG64`` from them (``pcg_setseq_128_srandom_r``: two steps of its 128-bit LCG) and
draws from one reused ``Generator``. A test checks it against ``default_rng`` over many
seeds and indices.
"""

from __future__ import annotations

import numpy as np

# numpy's SeedSequence constants (numpy/random/bit_generator.pyx; pool of 4 words).
_INIT_A, _MULT_A, _INIT_B, _MULT_B = 0x43B0D7E5, 0x931E8875, 0x8B51F9DD, 0x58F38DED
_MIX_MULT_L, _MIX_MULT_R, _XSHIFT = 0xCA01F9DD, 0x4973F715, 16
_POOL = 4
# PCG64's default 128-bit LCG multiplier.
_PCG_MULT = (2549297995355413924 << 64) | 4865540595714422341
_MASK128 = (1 << 128) - 1
_U32 = np.uint32


def _uint32_words(n: int) -> list:
    """``n`` (≥ 0) as little-endian 32-bit words, as SeedSequence splits an int."""
    words = []
    while True:
        words.append(n & 0xFFFFFFFF)
        n >>= 32
        if n == 0:
            return words


def seed_words(entropy_words: list) -> list:
    """SeedSequence(entropy).generate_state(4, uint64) for many entropies at once.

    ``entropy_words``: the entropy's 32-bit words, each an array (one entry per entropy)
    or a scalar. Returns four uint64 arrays."""
    size = max(np.size(w) for w in entropy_words)
    words = [np.broadcast_to(np.asarray(w, dtype=_U32), (size,)) for w in entropy_words]
    with np.errstate(over="ignore"):
        hash_const = _U32(_INIT_A)

        def hashmix(value):
            nonlocal hash_const
            value = value ^ hash_const
            hash_const = _U32(hash_const * _U32(_MULT_A))
            value = value * hash_const
            return value ^ (value >> _U32(_XSHIFT))

        def mix(x, y):
            result = _U32(_MIX_MULT_L) * x - _U32(_MIX_MULT_R) * y
            return result ^ (result >> _U32(_XSHIFT))

        zeros = np.zeros(size, dtype=_U32)
        pool = [hashmix(words[i] if i < len(words) else zeros) for i in range(_POOL)]
        for i_src in range(_POOL):
            for i_dst in range(_POOL):
                if i_src != i_dst:
                    pool[i_dst] = mix(pool[i_dst], hashmix(pool[i_src]))
        for i_src in range(_POOL, len(words)):
            for i_dst in range(_POOL):
                pool[i_dst] = mix(pool[i_dst], hashmix(words[i_src]))
        hash_const = _U32(_INIT_B)
        state = []
        for i_dst in range(2 * _POOL):
            value = pool[i_dst % _POOL] ^ hash_const
            hash_const = _U32(hash_const * _U32(_MULT_B))
            value = value * hash_const
            state.append(value ^ (value >> _U32(_XSHIFT)))
    return [state[2 * j].astype(np.uint64) | (state[2 * j + 1].astype(np.uint64) << np.uint64(32))
            for j in range(_POOL)]


def pcg64_state(v0: int, v1: int, v2: int, v3: int) -> tuple[int, int]:
    """PCG64's (state, increment) seeded with the four 64-bit words (numpy's
    ``pcg64_set_seed``: initstate = v0·2⁶⁴ + v1, initseq = v2·2⁶⁴ + v3)."""
    initstate = (v0 << 64) | v1
    inc = ((((v2 << 64) | v3) << 1) | 1) & _MASK128
    state = (inc + initstate) & _MASK128  # one step from 0 gives inc
    return (state * _PCG_MULT + inc) & _MASK128, inc


class SeededNormal:
    """``normal(k, σ, n)`` = ``numpy.random.default_rng([seed, k]).normal(0.0, σ, n)``,
    bit for bit (module docstring); the hashing is done ``block`` indices at a time."""

    def __init__(self, seed: int, *, block: int = 512):
        self.seed = int(seed)
        self._block = int(block)
        self._fast = self.seed >= 0
        self._seed_words = _uint32_words(self.seed) if self._fast else []
        self._bit_generator = np.random.PCG64(0)
        self._generator = np.random.Generator(self._bit_generator)
        self._start, self._words = None, None

    def normal(self, k: int, std: float, size: int) -> np.ndarray:
        """The ``size`` draws of sample ``k`` with standard deviation ``std``."""
        k = int(k)
        if not (self._fast and 0 <= k <= 0xFFFFFFFF):  # outside the one-word index: numpy itself
            return np.random.default_rng([self.seed, k]).normal(0.0, std, size)
        start = k - k % self._block
        if start != self._start:
            indices = np.arange(start, min(start + self._block, 0x100000000), dtype=np.uint64)
            self._words = [w.tolist() for w in seed_words(self._seed_words + [indices])]
            self._start = start
        i = k - start
        state, inc = pcg64_state(*(w[i] for w in self._words))
        self._bit_generator.state = {"bit_generator": "PCG64", "state": {"state": state, "inc": inc},
                                     "has_uint32": 0, "uinteger": 0}
        return self._generator.normal(0.0, std, size)
