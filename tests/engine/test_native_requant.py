"""The native backend's requantization shortcuts: each is allowed only where it is exact."""

import numpy as np


def test_the_logical_shift_requantization_is_allowed_only_where_it_is_the_floor():
    """rqu (AVX2's rq8): acc * M + rnd2 + 2^30 * 2^S must stay in [0, 2^63) and its shift
    in [0, 2^31) for every |acc| <= bound; then floor((v + 2^30 2^S) / 2^S) - 2^30 is floor(v /
    2^S) for every v, negative ones included, which a logical shift computes."""
    from branchguard.engine.native import RQU_BIAS, _fits_rqu

    def ok(bound, m, r, s):
        return _fits_rqu(bound, np.array([m]), np.array([r]), np.array([s]))

    assert ok(2**31, 32741, 1 << 15, 16)            # the shipped model's widest case
    assert not ok(2**31, 1 << 16, 1 << 15, 16)      # M = 2^(S) : acc * M reaches -2^47
    assert not ok(2**40, 1 << 15, 0, 16)            # a bound past 2^31 breaks it too
    assert not ok(2**31, 1 << 15, 1 << 46, 16)      # the shifted sum reaches 2^31
    for v in (-(1 << 46) + 1, -12345678, -1, 0, 1, 98765, (1 << 46) - 1):
        for s in (16, 20, 26):
            u = v + (RQU_BIAS << s)
            assert u >= 0 and (u >> s) - RQU_BIAS == v // (1 << s)
