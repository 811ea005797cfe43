"""The settled window of a run with several landings (analysis/metrics.py:
landing_settled_mask), against a hand-computed case."""

import numpy as np


def test_landing_settled_mask_after_each_landing_hand_computed():
    """Two landings: pressing 0.5-5 s (contact from 1 s) and 6.5-10 s (a
    planned lift-off and re-tare between; contact again from 7 s): settled
    from 1 + 2 s to 5 s and from 7 + 2 s to 10 s; a run of pressing without
    contact never settles."""
    from opspace.analysis.metrics import landing_settled_mask

    t = np.round(np.arange(0.0, 12.0, 0.5), 9)
    pressing = ((t >= 0.5) & (t < 5.0)) | ((t >= 6.5) & (t < 10.0)) | (t >= 11.0)
    in_contact = ((t >= 1.0) & (t < 5.5)) | ((t >= 7.0) & (t < 10.5))
    mask = landing_settled_mask(t, pressing, in_contact, 2.0)
    expected = ((t >= 3.0) & (t < 5.0)) | ((t >= 9.0) & (t < 10.0))
    assert mask.tolist() == expected.tolist()
    # one landing, pressing from then on: t ≥ first contact + settle
    one = landing_settled_mask(t, t >= 0.5, t >= 1.0, 2.0)
    assert one.tolist() == (t >= 3.0).tolist()


def test_planned_pressing_leaves_out_a_lift_offs_ramp_down():
    """10 N, a ramp down to −2 N (a lift-off), zero, a landing at 1 N, 10 N:
    pressing where F_d > 0 except the ramp down; a ramp up or a step down
    that stays above zero is still pressing."""
    from opspace.analysis.metrics import planned_pressing

    F = np.array([10, 10, 8, 4, 0, -2, -2, 0, 0, 1, 1, 5, 10, 8, 8, 10.0])
    expected = [1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1]
    assert planned_pressing(F).astype(int).tolist() == expected


def test_a_landing_that_never_touched_down_is_counted():
    from opspace.analysis.metrics import missed_landings

    pressing = np.array([1, 1, 1, 0, 0, 1, 1, 1, 0, 1, 1], bool)
    in_contact = np.array([0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1], bool)
    assert missed_landings(pressing, in_contact) == 1
    assert missed_landings(pressing, pressing) == 0
