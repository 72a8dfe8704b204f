"""half_peak_to_peak on a periodic window against the closed form of its parabolic refinement.

For x = A cos(tau - tau_peak) + c sampled every h, with the peak a distance d (|d| <= h/2) from
the centre sample (|d| <= h/2 for the nearest), the parabola through it and its neighbours has its vertex at
A [cos d + sin^2 d (1 + cos h) / (4 cos d)] + c (from cos(d -+ h) = cos d cos h +- sin d sin h).
With an even number of samples per period the trough sits at the same distance, so the half
peak-to-peak amplitude is that bracket times A, wherever the peak falls: in the middle, on the
first or last sample, or tied across the window's ends.
"""

from __future__ import annotations

import numpy as np
import pytest

from runner.analysis.forced.measures import half_peak_to_peak

N = 64
H = 2 * np.pi / N
A, C = 0.7, 0.2


def refined(d: float) -> float:
    return np.cos(d) + np.sin(d) ** 2 * (1.0 + np.cos(H)) / (4.0 * np.cos(d))


def window(peak_index: float, periods: int = 1) -> np.ndarray:
    """Samples k = 0 .. periods N (the last closes the window) of a cosine peaking at sample ``peak_index``."""
    k = np.arange(periods * N + 1)
    return A * np.cos(H * (k - peak_index)) + C


@pytest.mark.parametrize("peak, d", [(20.0, 0.0), (20.3, 0.3 * H), (0.0, 0.0), (0.25, 0.25 * H), (-0.25, 0.25 * H),
                                     (N - 1.0, 0.0), (N - 1.4, 0.4 * H), (-0.5, 0.5 * H), (0.5, 0.5 * H)])
def test_periodic_window_equals_the_closed_form_wherever_the_peak_falls(peak, d):
    assert half_peak_to_peak(window(peak), periodic=True) == pytest.approx(A * refined(d), rel=1e-13)


def test_the_result_does_not_depend_on_where_the_window_starts():
    x = window(7.3, periods=3)
    closed = x[:-1]
    base = half_peak_to_peak(x, periodic=True)
    for shift in range(0, 3 * N, 5):
        rolled = np.roll(closed, shift)
        assert half_peak_to_peak(np.append(rolled, rolled[0]), periodic=True) == pytest.approx(base, rel=1e-14)


def test_batch_axes_and_the_open_window_at_an_end():
    peaks = np.array([0.25, 10.0, -0.5])
    x = np.stack([window(p) for p in peaks], axis=1)
    got = half_peak_to_peak(x, periodic=True)
    np.testing.assert_allclose(got, A * np.array([refined(0.25 * H), 1.0, refined(0.5 * H)]), rtol=1e-13)
    # without ``periodic`` an extreme on an end sample gets the parabola of the three samples next to it,
    # centred one sample in (d = 0.75 h here): the closed form again, off centre, ~1e-6 A lower
    open_end = half_peak_to_peak(window(0.25))
    assert open_end == pytest.approx(0.5 * A * (refined(0.75 * H) + refined(0.25 * H)), rel=1e-13)
    assert A * refined(0.25 * H) - open_end > 5e-7 * A
