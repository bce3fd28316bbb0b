"""The event function of 7.6.1 (eq. 7.6 with A_E = lambda I): values, inverse, gradient, support."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swarmphys.world.events import Event, distance_for, peak, support_radius


def test_peak_and_hand_values() -> None:
    e = Event((3.0, -2.0), lam=1.0, threshold=1e-6)
    assert e.peak == pytest.approx(1.0 / (2.0 * math.pi))
    assert e.intensity((3.0, -2.0)) == pytest.approx(0.15915494309189535)
    # r = 1: e^(-1/2) / (2 pi);  r = 2 with lambda = 2: (2 / 2 pi) e^(-4)
    assert e.intensity((4.0, -2.0)) == pytest.approx(0.09653235263005391)
    assert Event((0.0, 0.0), lam=2.0, threshold=1e-9).intensity((0.0, 2.0)) == pytest.approx(
        math.exp(-4.0) / math.pi
    )


def test_figure_7_9_support_radius_is_two() -> None:
    """Fig. 7.9: lambda = 1 and out of R_E = 2 the function is null: F_E = e^-2 / 2 pi."""
    f_e = math.exp(-2.0) / (2.0 * math.pi)
    assert support_radius(1.0, f_e) == pytest.approx(2.0)
    e = Event((0.0, 0.0), 1.0, f_e * (1 + 1e-12))
    assert e.intensity((1.999, 0.0)) > 0.0
    assert e.intensity((2.001, 0.0)) == 0.0


def test_threshold_at_or_above_the_peak() -> None:
    assert support_radius(0.5, peak(0.5)) == 0.0
    with pytest.raises(ValueError, match="above the peak"):
        support_radius(0.5, 1.01 * peak(0.5))
    with pytest.raises(ValueError):
        distance_for(1.0, 0.0)


@settings(max_examples=200, deadline=None)
@given(
    lam=st.floats(0.01, 20.0),
    frac=st.floats(0.0, 0.999),
    angle=st.floats(-math.pi, math.pi),
)
def test_inverse_gives_the_distance(lam: float, frac: float, angle: float) -> None:
    threshold = peak(lam) * 1e-4
    e = Event((1.5, 2.5), lam, threshold)
    r = frac * e.radius
    p = (1.5 + r * math.cos(angle), 2.5 + r * math.sin(angle))
    assert distance_for(lam, e.intensity(p)) == pytest.approx(r, abs=1e-6 * max(1.0, e.radius))


@settings(max_examples=100, deadline=None)
@given(x=st.floats(-2.0, 2.0), y=st.floats(-2.0, 2.0), lam=st.floats(0.2, 5.0))
def test_gradient_matches_central_differences(x: float, y: float, lam: float) -> None:
    e = Event((0.3, -0.4), lam, 1e-12)
    h = 1e-6
    gx = (e.intensity((x + h, y)) - e.intensity((x - h, y))) / (2 * h)
    gy = (e.intensity((x, y + h)) - e.intensity((x, y - h))) / (2 * h)
    g = e.gradient((x, y))
    assert g[0] == pytest.approx(gx, abs=1e-6) and g[1] == pytest.approx(gy, abs=1e-6)


def test_gradient_points_at_the_event() -> None:
    """Hand value: lambda = 2 at (1, 0) from the centre: grad = -2 f (1, 0), f = e^-1 / pi."""
    g = Event((0.0, 0.0), 2.0, 1e-9).gradient((1.0, 0.0))
    assert g == pytest.approx((-2.0 * math.exp(-1.0) / math.pi, 0.0))


# the scenario file's defaults (formats.md): lambda 1.0, threshold 0.001. Then the peak is
# 1 / 2 pi = 0.159155 and R_E solves e^(-r^2 / 2) / 2 pi = 0.001: r^2 = 2 ln(1000 / 2 pi)
# = 2 x 5.06988 = 10.13976, r = 3.18430
DEFAULT_PEAK = 0.159155
DEFAULT_SUPPORT = 3.18430


def test_an_event_given_only_its_place_has_the_documented_defaults() -> None:
    """Catches Event's default lambda drifting from the one formats.md gives the scenario file
    (1.0): an event built with its place alone peaks at 1 / 2 pi and is detectable out to
    R_E = 3.184 m with the default threshold."""
    e = Event((1.0, 1.0))
    assert e.peak == pytest.approx(DEFAULT_PEAK, abs=1e-6)
    assert e.radius == pytest.approx(DEFAULT_SUPPORT, abs=1e-5)
    assert e.intensity((1.0 + 3.18, 1.0)) > 0.0 == e.intensity((1.0 + 3.19, 1.0))
