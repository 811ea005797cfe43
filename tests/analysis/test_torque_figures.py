"""The torque figures of a run: largest |τ|, largest change between ticks
and the 99th percentile of a tick's largest change."""

import numpy as np
import pytest

from opspace.analysis.metrics import Largest, torque_figures


def test_a_single_kick_shows_in_the_max_and_chatter_in_the_p99():
    ticks = 1001
    rng = np.random.default_rng(3)
    smooth = np.vstack([np.linspace(0.0, 1.0, ticks), np.full(ticks, -2.0)])
    kicked = smooth.copy()
    kicked[1, 500:] += 30.0  # one step of 30 N m on joint 2
    chatter = smooth + np.vstack([np.zeros(ticks), rng.choice([-4.0, 4.0], ticks)])
    s, k, c = (torque_figures(tau) for tau in (smooth, kicked, chatter))
    assert np.isclose(s["torque_jump_max_Nm"], 0.001)
    assert np.isclose(s["torque_jump_p99_Nm"], 0.001)
    # one kick: the max is it, the p99 does not see it (1 tick in 1000)
    assert np.isclose(k["torque_jump_max_Nm"], 30.0)
    assert np.isclose(k["torque_jump_p99_Nm"], 0.001)
    assert np.isclose(k["torque_max_Nm"], 28.0)
    # ±4 N m chatter: changes of 0 or 8 between ticks, about half of each,
    # so the 99th percentile is the max
    assert np.isclose(c["torque_jump_max_Nm"], 8.0, atol=1e-3)
    assert np.isclose(c["torque_jump_p99_Nm"], c["torque_jump_max_Nm"])
    # the per-tick figure is the largest joint's change, checked directly
    per_tick = np.abs(np.diff(chatter, axis=1)).max(axis=0)
    assert c["torque_jump_p99_Nm"] == np.percentile(per_tick, 99)


@pytest.mark.parametrize("n", [1, 2, 3, 99, 100, 101, 257, 1000, 4321, 20000])
def test_the_largest_values_give_numpy_s_percentile_and_max(n):
    """Largest(k) fed the values in pieces: the max and the 99th percentile
    of them all as np.percentile gives them, holding at most 2k (k the 1 %
    of the values, plus 3, as the runner's); ties and a NaN as numpy."""
    rng = np.random.default_rng(n)
    values = rng.exponential(size=n)
    values[rng.random(n) < 0.2] = 0.5  # ties
    k = int(np.ceil(0.01 * n)) + 3
    largest = Largest(k)
    for piece in np.array_split(values, max(1, n // 97)):
        largest.add(piece)
        assert largest._top.size <= 2 * k
    assert largest.n == n
    assert largest.max() == values.max()
    assert largest.percentile(99) == np.percentile(values, 99)  # (exactly)
    largest.add([np.nan])
    assert np.isnan(largest.max()) and np.isnan(largest.percentile(99))


def test_too_few_largest_values_for_a_percentile_say_so():
    largest = Largest(2)
    largest.add(np.arange(1000.0))
    with pytest.raises(ValueError, match="needs more than the 2 largest kept"):
        largest.percentile(99)


def test_a_percentile_beyond_the_k_largest_is_refused_not_guessed():
    """(Found by an independent review.) Largest(1) holds up to two values,
    of which only the largest is surely among the largest of all: a
    percentile that needs the second is refused, not read off a value kept
    by chance."""
    values = np.array([0.5, 0.6, 0.7, 0.8, 0.9, 0.1, 0.1, 0.1, 0.1, 0.1])
    largest = Largest(1)
    largest.add(values[:5])
    for value in values[5:]:
        largest.add([value])
    with pytest.raises(ValueError, match="needs more than the 1 largest kept"):
        largest.percentile(99)
