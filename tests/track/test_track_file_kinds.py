"""A directory or a device given as a track table or profile is named as such (hand-fuzzing).

``--track /tmp`` and ``--profile /dev/null`` said "(missing) ...; the file does not exist"
of paths that exist; now the message says what the path is.
"""

from __future__ import annotations

import os

import pytest

from railride.errors import DataFileError
from railride.track.measured import read_profile_csv
from railride.track.table import read_track_spectrum_csv

READERS = {"table": (read_track_spectrum_csv, "a track spectrum"),
           "profile": (read_profile_csv, "a profile")}


@pytest.mark.parametrize("reader", READERS)
def test_a_directory_is_named_a_directory(tmp_path, reader):
    read, what = READERS[reader]
    with pytest.raises(DataFileError) as info:
        read(tmp_path)
    assert str(info.value) == (f"{tmp_path} = 'a directory': expected an existing CSV file "
                               f"of {what}")


@pytest.mark.skipif(not os.path.exists("/dev/null"), reason="needs /dev/null")
@pytest.mark.parametrize("reader", READERS)
def test_a_device_is_not_a_regular_file(reader):
    read, what = READERS[reader]
    with pytest.raises(DataFileError) as info:
        read("/dev/null")
    assert str(info.value) == (f"/dev/null = 'not a regular file': expected an existing CSV "
                               f"file of {what}")


@pytest.mark.parametrize("reader", READERS)
def test_a_missing_file_is_still_missing(tmp_path, reader):
    read, what = READERS[reader]
    with pytest.raises(DataFileError) as info:
        read(tmp_path / "none.csv")
    assert str(info.value) == (f"{tmp_path / 'none.csv'} = (missing): expected an existing "
                               f"CSV file of {what}; the file does not exist")
