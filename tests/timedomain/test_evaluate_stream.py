"""RecordAccumulator: a record fed in chunks gives the in-memory measures.

Reference: evaluate_acceleration on the whole record (one chunk), and weight_signal (the
in-memory oversampling and weighting) for the 5 s window values; only the order of the
floating-point sums differs, so 1e-12 relative.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from railride.timedomain import evaluate


def record(fs: float, duration_s: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    sos = butter(2, [0.5, 20.0], btype="bandpass", fs=fs, output="sos")
    return 9.81 + 0.05 * sosfilt(sos, rng.standard_normal(int(round(duration_s * fs))))


@pytest.mark.parametrize("fs", [128.0, 200.0, 1000.0])     # m = 8, 5, 1
@pytest.mark.parametrize("chunk", [1, 17, 1000, 4099])
def test_chunked_equals_whole(fs, chunk):
    z = record(fs, {1: 6.0, 17: 30.0}.get(chunk, 180.0), seed=int(fs))  # chunk 1 is slow
    x, y = z[::-1].copy(), 2 * z - 9.81
    whole = evaluate.evaluate_acceleration(z, fs, ax=x, ay=y)
    parts = evaluate.evaluate_acceleration(z, fs, ax=x, ay=y, chunk_samples=chunk)
    for name, value in whole.values.items():
        assert parts.values[name] == pytest.approx(value, rel=1e-12), name
    np.testing.assert_allclose(parts.window_rms_z_m_s2, whole.window_rms_z_m_s2, rtol=1e-12)
    m = evaluate.oversampling_factor(fs)
    direct = evaluate.window_rms(evaluate.weight_signal(z, fs, "wb"), m * int(round(5 * fs)))
    np.testing.assert_allclose(whole.window_rms_z_m_s2, direct, rtol=1e-12)
