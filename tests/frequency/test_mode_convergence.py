"""How many bending modes are enough (issue 9, item 4).

Comfort measures at the centre and above both bogies, 0-20 Hz, ORE B176 high, 80/160/240
km/h, for ``bending_modes`` = 2, 4, 6, 8 against 12 modes. Measured largest relative
differences over speeds and the three points (a: RMS acceleration, aw: Wb-weighted RMS,
wz: Sperling):

=============================  =========  =========  =========  =========
vehicle                        N = 2      N = 4      N = 6      N = 8
=============================  =========  =========  =========  =========
coach (preset)      a / aw     1.3e-3 /   5.3e-4 /   3.2e-4 /   2.0e-4 /
                               3.6e-3     8.3e-4     5.4e-4     3.3e-4
stiff links, hb < 0 a / aw     1.0e-2 /   2.2e-3 /   2.0e-3 /   2.4e-4 /
                               1.0e-2     2.8e-3     2.3e-3     3.5e-4
=============================  =========  =========  =========  =========

Sperling's Wz moves about a fifth as much. For a 0–20 Hz evaluation the paper's two modes
are within 1 % (the modes above n = 3 lie beyond 50 Hz and act quasi-statically); four
modes bring it to 0.3 %, eight to 0.04 %.
"""

import dataclasses

import numpy as np
import pytest

from railride.pipeline.ride import ride_comfort
from vehicles import variants

SPEEDS = np.array([80.0, 160.0, 240.0]) / 3.6
MEASURES = ("a_rms_m_s2", "a_w_rms_m_s2", "wz")


@pytest.mark.parametrize(("name", "two_modes"), [("coach", 5e-3),
                                                 ("stiff-long-links-negative-hb", 1.5e-2)])
def test_comfort_converges_with_the_number_of_bending_modes(name, two_modes):
    base = variants()[name]
    results = {n: ride_comfort(dataclasses.replace(base, bending_modes=n), SPEEDS, rtol=1e-6)
               for n in (2, 4, 8, 12)}
    reference = results[12]

    def error(n):
        return max(np.max(np.abs(getattr(results[n], k) / getattr(reference, k) - 1))
                   for k in MEASURES)

    assert error(2) < two_modes
    assert error(8) < 5e-4
    assert error(8) < error(4) < error(2)
