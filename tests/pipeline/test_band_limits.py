"""Integration bands beyond the model or too narrow for a grid (found by hand-fuzzing the CLI).

``railride comfort --fmax 1e300`` overflowed the equations of motion and the error blamed
the vehicle ("symmetric system: ... singular or overflow at 7.6e294 Hz"); ``--fmax 1e5`` ran
and printed numbers 69 % uncertain; ``--fmin 19.9999999999999 --fmax 20`` (and 0 to 5e-324)
failed on repeated grid points with an error about ``frequency_hz``, a name the user never
gave. Each is now refused with one line naming ``band_hz``; ``frf``/``psd`` (a uniform grid
of ``--n`` points) refuse a band of a few ulps naming ``--fmax``.
"""

from __future__ import annotations

import math

import pytest

from railride.cli import main
from railride.errors import ParameterError
from railride.pipeline.ride import MAX_BAND_HZ, ride_comfort


@pytest.mark.parametrize(("band", "expected"), [
    ((0.0, 1e300), r"band_hz = \(0.0, 1e\+300\): expected fmax <= 1000 Hz"),
    ((0.0, 1e5), r"band_hz = \(0.0, 100000.0\): expected fmax <= 1000 Hz"),
    ((0.0, 1000.0000000000001), r"expected fmax <= 1000 Hz"),
    ((19.9999999999999, 20.0), r"band_hz = \(19.9999999999999, 20.0\): expected fmax - fmin "
                               r">= 1e-06 Hz"),
    ((0.0, 5e-324), r"expected fmax - fmin >= 1e-06 Hz"),
    ((1e-300, 1e-299), r"expected fmax - fmin >= 1e-06 Hz"),
])
def test_bands_beyond_the_model_or_without_room_are_refused(coach, band, expected):
    with pytest.raises(ParameterError, match=expected):
        ride_comfort(coach, 30.0, band_hz=band, measures=["a_rms"])


def test_the_widest_band_still_computes(coach):
    result = ride_comfort(coach, 30.0, band_hz=(0.0, MAX_BAND_HZ), measures=["a_rms"])
    assert all(math.isfinite(a) and a > 0 for a in result.a_rms_m_s2.ravel())


@pytest.mark.parametrize("args", [
    ["comfort", "--speed", "160", "--fmax", "1e300", "--json"],
    ["comfort", "--speed", "160", "--fmin", "19.9999999999999", "--fmax", "20", "--json"],
    ["sweep", "--parameter", "carbody.mass", "--values", "3e4", "--speed", "160",
     "--fmax", "1e300", "-o", "-"],
])
def test_the_command_line_says_band_hz_in_one_line(capsys, args):
    status = main(args)
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert status == 2 and len(err) == 1 and captured.out == ""
    assert err[0].startswith("railride: error: band_hz = ")


@pytest.mark.parametrize("command", ["frf", "psd"])
def test_a_grid_of_a_few_ulps_names_fmax(capsys, tmp_path, command):
    out = tmp_path / "t.csv"
    status = main([command, "--speed", "160", "--fmin", "5e-324", "--fmax", "1e-323",
                   "-o", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and not out.exists()
    assert err[0] == ("railride: error: Invalid value for '--fmax': 1e-323 Hz: expected a band "
                      "from --fmin (5e-324 Hz) wide enough for 2001 distinct frequencies")
