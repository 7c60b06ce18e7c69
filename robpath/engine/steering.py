"""Heading-angle steering on a unicycle (the paper's Appendix A, read correctly).

Δθ* = atan2(F_lr, F_fr) of the total force in the body frame; the turn is limited to ω_max·Δt, and the speed is
scaled by max(0, cos e) of the heading error e that is left, so a misaligned robot slows down or turns in place.
Shapes: N robots; angles in radians.
"""

from __future__ import annotations

import numpy as np


def wrap_angle(theta: np.ndarray) -> np.ndarray:
    """Angles wrapped to (−π, π]."""
    wrapped = np.mod(theta + np.pi, 2 * np.pi) - np.pi
    return np.where(wrapped == -np.pi, np.pi, wrapped)


def wrap_turned(theta: np.ndarray) -> np.ndarray:
    """``wrap_angle`` for angles within (−3π, 3π], such as a wrapped heading plus one step's turn: two compares,
    several times cheaper than np.mod on large arrays. Other angles go through ``wrap_angle``."""
    out = np.where(theta > np.pi, theta - 2 * np.pi, theta)
    out = np.where(out <= -np.pi, out + 2 * np.pi, out)
    if len(out) and not (-np.pi < out.min() and out.max() <= np.pi):
        return wrap_angle(theta)
    return out


def desired_turn(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Δθ* = atan2(F_lr, F_fr) ∈ (−π, π]; 0 where the force is zero.

    cos_h, sin_h (N,): the heading as a unit vector; force (N, 2) → (N,)."""
    f_front = force[:, 0] * cos_h + force[:, 1] * sin_h
    f_front += 0.0        # −0 becomes +0 (and nothing else changes): a zero force gives atan2(±0, +0) = ±0, no turn
    f_left = force[:, 1] * cos_h - force[:, 0] * sin_h
    return np.arctan2(f_left, f_front)


def steer(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray, max_turn_rate: np.ndarray, dt: float,
          speed_cap: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """One steering step: turn first (as in (A2)), then the speed.

    cos_h, sin_h (N,): the heading as a unit vector; force (N, 2); max_turn_rate (N,) [rad/s]; speed_cap (N,)
    [m/s], already the minimum of v_max, k_v|F|, ρ_g/Δt and the clearance cap. Returns (speed (N,) [m/s],
    turn rate (N,) [rad/s], (cos, sin) of the heading after the turn, each (N,)).

    The new heading's unit vector needs no trigonometry for most robots: one whose turn is not limited now faces
    along the force, F/|F|, and one without force has not turned. The others (a limited turn, or a force too
    small for F/|F| in floating point) are rotated from where they faced by the turn.
    """
    want = desired_turn(cos_h, sin_h, force)
    limit = max_turn_rate * dt
    turn = np.minimum(np.maximum(want, -limit), limit)
    fx, fy = force[:, 0], force[:, 1]
    size2 = fx * fx + fy * fy
    # F/|F| is exact to rounding while |F|² is a normal float, not for a force below ~1e-154 (its square is
    # subnormal and has lost digits): those are rotated like limited turns
    exact = size2 >= np.finfo(size2.dtype).tiny
    inverse = np.divide(1.0, np.sqrt(size2), out=np.zeros_like(size2), where=exact)
    new_cos = np.where(exact, fx * inverse, cos_h)
    new_sin = np.where(exact, fy * inverse, sin_h)
    # the heading error left after the turn is zero unless the turn was limited, and cos 0 = 1 exactly:
    # the cosine is needed for the limited robots only
    speed = speed_cap.copy()
    limited = np.flatnonzero(want != turn)
    if len(limited):
        speed[limited] *= np.maximum(0.0, np.cos(want.take(limited) - turn.take(limited)))
    rotated = np.flatnonzero((want != turn) | (~exact & (turn != 0)))
    if len(rotated):
        c, s = cos_h.take(rotated), sin_h.take(rotated)
        step = turn.take(rotated)
        cos_t, sin_t = np.cos(step), np.sin(step)
        new_cos[rotated] = c * cos_t - s * sin_t
        new_sin[rotated] = s * cos_t + c * sin_t
    return speed, turn / dt, (new_cos, new_sin)
