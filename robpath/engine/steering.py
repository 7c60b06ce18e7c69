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


def body_force(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The force in the robot's frame: (F_front, F_left), each (N,). cos_h, sin_h (N,): the heading as a unit
    vector; force (N, 2)."""
    f_front = force[:, 0] * cos_h + force[:, 1] * sin_h
    f_front += 0.0        # −0 becomes +0 (and nothing else changes): a zero force gives atan2(±0, +0) = ±0, no turn
    f_left = force[:, 1] * cos_h - force[:, 0] * sin_h
    return f_front, f_left


def steer(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray, max_turn_rate: np.ndarray, dt: float,
          speed_cap: np.ndarray, limit_unit: tuple[np.ndarray, np.ndarray] | None = None
          ) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """One steering step: turn first (as in (A2)), then the speed.

    cos_h, sin_h (N,): the heading as a unit vector; force (N, 2); max_turn_rate (N,) [rad/s]; speed_cap (N,)
    [m/s], already the minimum of v_max, k_v|F|, ρ_g/Δt and the clearance cap; limit_unit: (cos, sin) of
    max_turn_rate·Δt, each (N,), if the caller keeps them (they are constants of a run). Returns (speed (N,)
    [m/s], turn rate (N,) [rad/s], (cos, sin) of the heading after the turn, each (N,)).

    No trigonometry but one atan2 for almost every robot. One whose turn is not limited now faces along the
    force, F/|F|, and keeps its speed cap (no heading error is left); one without force has not turned. A limited
    one turned by ±ω_max·Δt, whose cos and sin are the limit's, and its error e = Δθ* ∓ ω_max·Δt has
    cos e = (F_front cos t + F_left sin t) / |F|. Only a force too small for F/|F| in floating point (below
    ~1e-154, where |F|² is subnormal) takes cos and sin of its turn.
    """
    f_front, f_left = body_force(cos_h, sin_h, force)
    want = np.arctan2(f_left, f_front)
    limit = max_turn_rate * dt
    turn = np.minimum(np.maximum(want, -limit), limit)
    fx, fy = force[:, 0], force[:, 1]
    size2 = fx * fx + fy * fy
    exact = size2 >= np.finfo(size2.dtype).tiny
    inverse = np.divide(1.0, np.sqrt(size2), out=np.zeros_like(size2), where=exact)
    new_cos = np.where(exact, fx * inverse, cos_h)
    new_sin = np.where(exact, fy * inverse, sin_h)
    speed = speed_cap.copy()
    limited = want != turn
    rows = np.flatnonzero(limited & exact)
    if len(rows):
        if limit_unit is None:
            cos_l, sin_l = np.cos(limit.take(rows)), np.sin(limit.take(rows))
        else:
            cos_l, sin_l = limit_unit[0].take(rows), limit_unit[1].take(rows)
        sin_t = np.sign(turn.take(rows)) * sin_l
        error_cos = (f_front.take(rows) * cos_l + f_left.take(rows) * sin_t) * inverse.take(rows)
        speed[rows] *= np.minimum(np.maximum(error_cos, 0.0), 1.0)
        _rotate(new_cos, new_sin, rows, cos_h, sin_h, cos_l, sin_t)
    rows = np.flatnonzero(~exact & ((turn != 0) | limited))
    if len(rows):
        step = turn.take(rows)
        speed[rows] *= np.maximum(0.0, np.cos(want.take(rows) - step))
        _rotate(new_cos, new_sin, rows, cos_h, sin_h, np.cos(step), np.sin(step))
    return speed, turn / dt, (new_cos, new_sin)


def _rotate(new_cos, new_sin, rows, cos_h, sin_h, cos_t, sin_t) -> None:
    """new[rows] = the heading (cos_h, sin_h)[rows] turned by the angle whose cos and sin are given (per row)."""
    c, s = cos_h.take(rows), sin_h.take(rows)
    new_cos[rows] = c * cos_t - s * sin_t
    new_sin[rows] = s * cos_t + c * sin_t
