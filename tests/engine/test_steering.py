"""Steering's shortcuts against plain trigonometry: the new heading's unit vector, the speed factor, the wrap."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robpath.engine.benchworld import bench_scenario
from robpath.engine.simulation import Simulation
from robpath.engine.steering import steer, wrap_angle, wrap_turned

DT = 0.05
angles = st.floats(-math.pi, math.pi, allow_nan=False)
# zero, ordinary forces, and forces whose square is subnormal or zero (|F| below ~1.5e-154)
components = st.one_of(st.just(0.0), st.floats(-50, 50, allow_nan=False),
                       st.sampled_from([1e-300, -1e-300, 2.6e-160, -2.6e-160, 3e-155, 1.2e-154]))


@settings(max_examples=300, deadline=None, database=None)
@given(heading=angles, fx=components, fy=components, turn_rate=st.one_of(st.just(0.0), st.floats(0.1, 20.0)),
       cap=st.floats(0.0, 2.0), kept=st.booleans())
def test_steer_matches_the_trigonometric_reading(heading, fx, fy, turn_rate, cap, kept):
    """turn = clip(atan2(F_left, F_front), ±ω_max Δt); speed = cap · max(0, cos(the error left)); the returned
    unit vector is (cos, sin) of heading + turn; with or without the caller's cos and sin of the turn limit."""
    h = np.array([heading])
    limit_unit = (np.cos([turn_rate * DT]), np.sin([turn_rate * DT])) if kept else None
    speed, omega, (c, s) = steer(np.cos(h), np.sin(h), np.array([[fx, fy]]), np.array([turn_rate]), DT,
                                 np.array([cap]), limit_unit=limit_unit)
    body = 0.0 if fx == fy == 0 else math.atan2(fy * math.cos(heading) - fx * math.sin(heading),
                                                fx * math.cos(heading) + fy * math.sin(heading))
    limit = turn_rate * DT
    turn = min(max(body, -limit), limit)
    assert math.isclose(omega[0] * DT, turn, abs_tol=1e-12)
    assert math.isclose(speed[0], cap * max(0.0, math.cos(body - turn)), rel_tol=1e-12, abs_tol=1e-15)
    assert math.isclose(c[0], math.cos(heading + turn), abs_tol=1e-12)
    assert math.isclose(s[0], math.sin(heading + turn), abs_tol=1e-12)


def test_zero_force_keeps_the_heading():
    """Whatever the heading: −0 components must not read as a force straight behind (atan2(0, −0) = π)."""
    h = np.array([0.3, -2.0, math.pi, -math.pi / 2])
    speed, omega, (c, s) = steer(np.cos(h), np.sin(h), np.zeros((4, 2)), np.full(4, 1.5), DT, np.ones(4))
    assert np.all(omega == 0) and np.array_equal(c, np.cos(h)) and np.array_equal(s, np.sin(h))


@settings(max_examples=300, deadline=None, database=None)
@given(st.floats(-3 * math.pi + 1e-9, 3 * math.pi, allow_nan=False))
def test_wrap_turned_agrees_with_wrap_angle(theta):
    fast, slow = wrap_turned(np.array([theta]))[0], wrap_angle(np.array([theta]))[0]
    assert -math.pi < fast <= math.pi
    assert math.isclose(fast, slow, abs_tol=1e-12) or math.isclose(abs(fast - slow), 2 * math.pi, abs_tol=1e-12)


def test_wrap_turned_falls_back_for_bigger_angles():
    theta = np.array([10 * math.pi + 0.25, -7.5 * math.pi])
    assert np.allclose(wrap_turned(theta), wrap_angle(theta))


def test_the_heading_unit_kept_by_steps_stays_the_headings_cosine_and_sine():
    """The engine integrates with the unit vector steering handed on, not with cos/sin of the angle: over a
    crowded run they must not drift apart."""
    sim = Simulation(bench_scenario(300))
    for _ in range(200):
        sim.step()
    cos_h, sin_h = sim.heading_unit
    assert np.abs(cos_h - np.cos(sim.heading)).max() < 1e-9
    assert np.abs(sin_h - np.sin(sim.heading)).max() < 1e-9
    moved = sim.vel * sim.dt
    assert np.allclose(moved[:, 0], sim.speed * np.cos(sim.heading) * sim.dt, atol=1e-12)
