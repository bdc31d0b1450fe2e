"""SeededNormal draws exactly what numpy.random.default_rng([seed, k]).normal draws."""

import numpy as np
import pytest

from hand_drake.hand.seeded_noise import SeededNormal, seed_words


@pytest.mark.parametrize("seed", [0, 1, 8, 123456, 2**32 - 1, 2**32, 2**40 + 17])
def test_the_draws_are_numpys_bit_for_bit(seed):
    noise = SeededNormal(seed, block=64)
    rng = np.random.default_rng(99)
    # Within a block, across block boundaries, backwards, far ahead, and past 32-bit indices.
    ks = [0, 1, 63, 64, 65, 5000, 4999, 3, 2**31, 2**32 - 1, 2**32, 2**40] + rng.integers(0, 10**6, 200).tolist()
    for k in ks:
        for std, size in ((1e-3, 7), (0.5, 3)):
            expected = np.random.default_rng([seed, k]).normal(0.0, std, size)
            np.testing.assert_array_equal(noise.normal(k, std, size), expected, err_msg=f"seed {seed}, k {k}")


def test_the_vectorised_seed_sequence_is_numpys():
    ks = np.arange(1000, dtype=np.uint64)
    words = seed_words([5, 77, ks])  # a three-word entropy: [5, 77, k]
    for k in (0, 1, 500, 999):
        expected = np.random.SeedSequence([5, 77, k]).generate_state(4, np.uint64)
        np.testing.assert_array_equal([w[k] for w in words], expected)


def test_a_negative_seed_is_refused_as_numpy_refuses_it():
    with pytest.raises(ValueError):
        SeededNormal(-1).normal(0, 1.0, 3)
