"""Benchmark: the comfort map (a_rms and N_MV at three points, 1,000 speeds, rtol 1e-4).

Compares railride.pipeline.ride.ride_comfort — Hp± solved once on nested grids shared by every
speed, vectorised over frequency and speed, adaptive grid — against a straightforward
implementation measured in the same run: for every speed and every point of a fixed fine
grid, assemble and solve the two 4×4 systems (eqs 37–38), form the response at the three
points (eqs 46–47, 51), the acceleration PSD (eq 67) and the weighted integrand, then
integrate with Simpson's rule.

The straightforward path takes about a minute and a half for all 1,000 speeds, so by
default it is timed on every 20th speed and its time scaled by the number of speeds
(its cost is exactly linear in them); ``--full`` times it on all of them.

Run: ``python benchmarks/bench_comfort_map.py [--full] [--points N]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import simpson

from railride.comfort.measures import nmv_gaussian_quantile
from railride.comfort.weighting import weighting_response
from railride.model.assembly import assemble_model
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.track.registry import track_spectrum


def straightforward(vehicle, speeds, n_points):
    """A fresh solve per frequency point and per speed on a fixed grid."""
    model = assemble_model(vehicle)
    track = track_spectrum("ore-b176-high")
    L = vehicle.carbody.length
    ac, ab = vehicle.carbody.bogie_semi_spacing, vehicle.bogie.semi_wheelbase
    xs = [L / 2, L / 2 + ac, L / 2 - ac]
    x2 = [float(v) for v in model.mode_shapes(np.array(xs))[0]]
    x3 = [float(v) for v in model.mode_shapes(np.array(xs))[1]]
    d = np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])
    f = np.linspace(0.0, 20.0, n_points)
    wb2 = [abs(complex(weighting_response("wb", np.array([fi]))[0])) ** 2 for fi in f]
    a_rms = np.empty((len(speeds), 3))
    n_mv = np.empty((len(speeds), 3))
    for i, v in enumerate(speeds):
        acc = np.zeros((3, n_points))
        for k, fk in enumerate(f):
            w = 2 * np.pi * fk
            eta = np.exp(1j * w * d / v)
            e_sym = np.array([eta.sum(), eta[0] - eta[1] - eta[2] + eta[3]]) / 4
            e_anti = np.array([eta[0] + eta[1] - eta[2] - eta[3],
                               eta[0] - eta[1] + eta[2] - eta[3]]) / 4
            out = []
            for s, e in ((model.symmetric, e_sym), (model.antisymmetric, e_anti)):
                z = -(w**2) * s.mass + 1j * w * s.damping + s.stiffness
                out.append(np.linalg.solve(z, (1j * w * s.input_damping + s.input_stiffness) @ e))
            p, m = out
            g = 2 * float(track.spatial_psd(w / v)) / v
            for j in range(3):
                h = p[0] + (xs[j] - L / 2) * m[0] + x2[j] * p[1] + x3[j] * m[1]
                acc[j, k] = w**4 * abs(h) ** 2 * g
        a_rms[i] = np.sqrt(simpson(acc, x=f, axis=-1))
        n_mv[i] = nmv_gaussian_quantile(np.sqrt(simpson(acc * np.array(wb2), x=f, axis=-1)))
    return a_rms, n_mv


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="time the slow path on all speeds")
    parser.add_argument("--points", type=int, default=8193,
                        help="fixed grid of the straightforward path (default 8193)")
    args = parser.parse_args()
    vehicle = preset()
    speeds = np.linspace(20.0, 350.0, 1000) / 3.6

    t0 = time.perf_counter()
    fast = ride_comfort(vehicle, speeds, rtol=1e-4, measures=["a_rms", "n_mv"])
    t_fast = time.perf_counter() - t0

    subset = np.arange(speeds.size) if args.full else np.arange(0, speeds.size, 20)
    t0 = time.perf_counter()
    a_slow, n_slow = straightforward(vehicle, speeds[subset], args.points)
    t_slow_subset = time.perf_counter() - t0
    t_slow = t_slow_subset * speeds.size / subset.size

    d_nmv = np.max(np.abs(fast.n_mv[subset] - n_slow) / n_slow)
    d_rms = np.max(np.abs(fast.a_rms_m_s2[subset] - a_slow) / a_slow)
    print("comfort map: preset 'coach', ORE B176 high, 0-20 Hz, 1000 speeds 20-350 km/h, "
          "3 points, rtol 1e-4")
    print(f"  railride.ride_comfort : {t_fast:8.3f} s   (grids of "
          f"{fast.n_frequencies.min()}-{fast.n_frequencies.max()} points, "
          f"max estimated error {fast.error_estimate.max():.2g})")
    scale = speeds.size / subset.size
    what = "all" if args.full else f"{subset.size} of 1000 speeds, scaled x{scale:g}"
    print(f"  straightforward       : {t_slow:8.3f} s   ({args.points}-point grid, "
          f"timed on {what}: {t_slow_subset:.2f} s)")
    print(f"  ratio                 : {t_slow / t_fast:8.1f} x")
    print(f"  largest relative difference: N_MV {d_nmv:.2e}, a_rms {d_rms:.2e}")


if __name__ == "__main__":
    main()
