"""LIPM maths of §4: eq (3) in closed form, Table 1, eqs (4)-(6), Fig 10."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz import lipm
from meltran_viz.errors import ExchangeError
from meltran_viz.lipm import Orbit, Pattern

G = 9.81
Y_C = 0.25
T_C = math.sqrt(Y_C / G)


def test_orbit_is_the_closed_form_solution_of_eq3() -> None:
    """x(t) satisfies x'' = (g / y_c) x (checked by central differences) and starts at (x_bar, v_bar)."""
    orbit = Orbit(0.0, 0.3, t_bar=1.0, t_c=T_C)
    assert orbit.state(1.0) == pytest.approx((0.0, 0.3))
    h = 1e-4
    for t in (0.7, 1.0, 1.2):
        x_m, x_0, x_p = (orbit.state(t + k * h)[0] for k in (-1, 0, 1))
        assert (x_p - 2 * x_0 + x_m) / h**2 == pytest.approx(G / Y_C * x_0, rel=1e-5, abs=1e-6)


def test_orbital_energy_is_conserved() -> None:
    """E = -g/(2 y_c) x^2 + v^2 / 2 is the same all along an orbit."""
    orbit = Orbit(-0.02, 0.0, 0.0, T_C)
    energies = [lipm.orbital_energy(*orbit.state(t), T_C) for t in (-0.3, -0.1, 0.0, 0.2)]
    assert max(energies) - min(energies) < 1e-12
    assert energies[0] == pytest.approx(-G / (2 * Y_C) * 0.02**2)


def test_exchange_between_two_pattern_ii_phases_is_at_half_step() -> None:
    """Eq (4): with equal energies (II -> II, same v_bar), x_f = s/2; eq (5) by hand.

    s = 0.12 m, v_bar = 0.3 m/s: x_f = 0.06 m; v_f = sqrt(0.09 + 39.24 * 0.0036) = 0.4801 m/s;
    eq (6): tau = T_c ln((0.06 + T_c v_f) / (T_c 0.3)).
    """
    ex = lipm.support_exchange(0.0, 0.3, 0.0, 0.3, 0.12, T_C)
    assert ex.x_f == pytest.approx(0.06)
    assert ex.v_f == pytest.approx(math.sqrt(0.09 + G / Y_C * 0.06**2))
    assert ex.tau == pytest.approx(T_C * math.log((0.06 + T_C * ex.v_f) / (T_C * 0.3)))


def test_exchange_from_ii_to_iii_by_hand() -> None:
    """Eq (4) II (v_bar 0.3) -> III (x_bar -0.02), s = 0.12 m.

    E1 = 0.045, E2 = -19.62 * 0.0004 = -0.007848; x_f = (0.25/9.81)/0.12 * (E2 - E1) + 0.06 = 0.0487768 m.
    """
    ex = lipm.support_exchange(0.0, 0.3, -0.02, 0.0, 0.12, T_C)
    e1, e2 = 0.045, -G / (2 * Y_C) * 0.0004
    assert ex.x_f == pytest.approx(Y_C / G / 0.12 * (e2 - e1) + 0.06)
    assert ex.x_f == pytest.approx(0.0487768, abs=1e-7)
    # After the exchange the CoM lies on the III orbit of the new foot (same energy).
    assert lipm.orbital_energy(ex.x_f - 0.12, ex.v_f, T_C) == pytest.approx(e2, abs=1e-12)


def test_impossible_exchanges_raise_instead_of_nan() -> None:
    """No real v_f, or x_f outside the step, or s = 0, raise ExchangeError (never NaN)."""
    with pytest.raises(ExchangeError, match="outside the step"):
        lipm.support_exchange(0.0, 1.5, -0.02, 0.0, 0.10, T_C)
    with pytest.raises(ExchangeError, match="zero"):
        lipm.support_exchange(0.0, 0.3, 0.0, 0.3, 0.0, T_C)
    with pytest.raises(ExchangeError):
        # III (turning behind) cannot exchange forward onto a foot ahead: it never gets there.
        lipm.support_exchange(-0.03, 0.0, 0.0, 0.3, 0.12, T_C)


def test_fig10_transitions() -> None:
    """Fig 10: forward motion goes to II or III by the sign of s2, backward motion to I or IV."""
    assert lipm.next_pattern(Pattern.II, True) is Pattern.II
    assert lipm.next_pattern(Pattern.II, False) is Pattern.III
    assert lipm.next_pattern(Pattern.I, True) is Pattern.II
    assert lipm.next_pattern(Pattern.I, False) is Pattern.III
    assert lipm.next_pattern(Pattern.III, True) is Pattern.I
    assert lipm.next_pattern(Pattern.III, False) is Pattern.IV
    assert lipm.next_pattern(Pattern.IV, False) is Pattern.IV
    assert lipm.next_pattern(Pattern.IV, True) is Pattern.I


def test_table1_parameters_round_trip() -> None:
    """pattern_parameters gives the signs of Table 1 and pattern_of recognises them."""
    for pattern in Pattern:
        x_bar, v_bar = lipm.pattern_parameters(pattern, 0.3, 0.02)
        assert lipm.pattern_of(x_bar, v_bar) is pattern


@settings(max_examples=100, deadline=None)
@given(
    s=st.floats(0.10, 0.16),
    first=st.sampled_from([Pattern.I, Pattern.II]),
    second=st.sampled_from([Pattern.II, Pattern.III]),
)
def test_exchange_lands_on_both_orbits(s: float, first: Pattern, second: Pattern) -> None:
    """For Table 2 step lengths, following the old orbit for tau reaches (x_f, v_f), which is on the new orbit."""
    xb1, vb1 = lipm.pattern_parameters(first, 0.3, 0.02)
    xb2, vb2 = lipm.pattern_parameters(second, 0.3, 0.02)
    ex = lipm.support_exchange(xb1, vb1, xb2, vb2, s, T_C)
    x, v = Orbit(xb1, vb1, 0.0, T_C).state(ex.tau)
    assert x == pytest.approx(ex.x_f, abs=1e-9)
    assert v == pytest.approx(ex.v_f, abs=1e-9)
    new = lipm.orbit_through(xb2, vb2, ex.x_f - s, ex.v_f, ex.tau, T_C)
    assert new.state(ex.tau) == pytest.approx((ex.x_f - s, ex.v_f), abs=1e-9)


def test_closed_form_and_plant_match_numerical_integration() -> None:
    """Eq (3) in closed form and the plant's exact step of eq (1) agree with scipy's ODE solver."""
    from scipy.integrate import solve_ivp

    from meltran_viz.controller import Plant

    orbit = Orbit(0.02, 0.0, 0.0, T_C)
    sol = solve_ivp(lambda t, y: [y[1], G / Y_C * y[0]], (0.0, 0.4), [0.02, 0.0], rtol=1e-11, atol=1e-13)
    assert orbit.state(0.4) == pytest.approx(tuple(sol.y[:, -1]), rel=1e-8)
    mass, u1, dt = 4.7, 0.8, 0.001
    plant = Plant(mass, Y_C, dt)
    ode = solve_ivp(
        lambda t, y: [y[1], G / Y_C * y[0] + u1 / (mass * Y_C)], (0.0, dt), [0.03, 0.2], rtol=1e-12, atol=1e-14
    )
    assert plant.step(0.03, 0.2, u1) == pytest.approx(tuple(ode.y[:, -1]), rel=1e-9)
