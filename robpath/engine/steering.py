"""Heading-angle steering on a unicycle (the paper's Appendix A, read correctly).

Δθ* = atan2(F_lr, F_fr) of the total force in the body frame; the turn is limited to ω_max·Δt, and the speed is
scaled by max(0, cos e) of the heading error e that is left, so a misaligned robot slows down or turns in place.
Shapes: N robots; angles in radians.
"""

from __future__ import annotations

import numpy as np


def wrap_angle(theta: np.ndarray) -> np.ndarray:
    """Angles wrapped to (−π, π].

    Parameters
    ----------
    theta : ndarray
        Angles [rad], any shape.

    Returns
    -------
    ndarray
        The same angles in (−π, π]; −π becomes π.

    Examples
    --------
    >>> wrap_angle(np.array([np.pi, -np.pi, 1.5 * np.pi])).round(4).tolist()
    [3.1416, 3.1416, -1.5708]
    """
    wrapped = np.mod(theta + np.pi, 2 * np.pi) - np.pi
    return np.where(wrapped == -np.pi, np.pi, wrapped)


def wrap_turned(theta: np.ndarray) -> np.ndarray:
    """``wrap_angle`` for angles within (−3π, 3π], such as a wrapped heading plus one step's turn: two compares,
    several times cheaper than np.mod on large arrays. Other angles go through ``wrap_angle``.

    Parameters
    ----------
    theta : ndarray, shape (N,)
        Angles [rad].

    Returns
    -------
    ndarray, shape (N,)
        The same angles in (−π, π].

    Examples
    --------
    >>> wrap_turned(np.array([4.0, -4.0, 1.0])).round(4).tolist()
    [-2.2832, 2.2832, 1.0]
    """
    out = np.where(theta > np.pi, theta - 2 * np.pi, theta)
    out = np.where(out <= -np.pi, out + 2 * np.pi, out)
    if len(out) and not (-np.pi < out.min() and out.max() <= np.pi):
        return wrap_angle(theta)
    return out


def body_force(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The force in the robot's frame (``docs/model.md`` §3.1).

    Parameters
    ----------
    cos_h, sin_h : ndarray, shape (N,)
        The heading as a unit vector.
    force : ndarray, shape (N, 2)
        The force in the world frame.

    Returns
    -------
    f_front, f_left : ndarray, shape (N,)
        F_fr along the heading, and F_lr to its left (counter-clockwise).

    Examples
    --------
    A robot facing +y feels (1, 2) as 2 ahead and 1 to its right:

    >>> f_front, f_left = body_force(np.array([0.0]), np.array([1.0]), np.array([[1.0, 2.0]]))
    >>> f_front.tolist(), f_left.tolist()
    ([2.0], [-1.0])
    """
    f_front = force[:, 0] * cos_h + force[:, 1] * sin_h
    f_front += 0.0        # −0 becomes +0 (and nothing else changes): a zero force gives atan2(±0, +0) = ±0, no turn
    f_left = force[:, 1] * cos_h - force[:, 0] * sin_h
    return f_front, f_left


def steer(cos_h: np.ndarray, sin_h: np.ndarray, force: np.ndarray, max_turn_rate: np.ndarray, dt: float,
          speed_cap: np.ndarray, limit_unit: tuple[np.ndarray, np.ndarray] | None = None
          ) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """One steering step: turn first (as in (A2)), then the speed (``docs/model.md`` §3.1–§3.2).

    Parameters
    ----------
    cos_h, sin_h, force
        As for ``body_force``: the headings, and the (N, 2) vector each robot steers by.
    max_turn_rate : ndarray, shape (N,)
        ω_max [rad/s].
    dt : float
        Δt [s].
    speed_cap : ndarray, shape (N,)
        [m/s], already the minimum of v_max, k_v|F|, ρ_g/Δt and the clearance cap.
    limit_unit : (ndarray, ndarray), each shape (N,), optional
        (cos, sin) of max_turn_rate·Δt, if the caller keeps them (they are constants of a run).

    Returns
    -------
    speed : ndarray, shape (N,)
        [m/s], the cap times clip(cos e, 0, 1) of the heading error e left after the turn.
    turn_rate : ndarray, shape (N,)
        [rad/s].
    heading : (ndarray, ndarray), each shape (N,)
        (cos, sin) of the heading after the turn.

    Examples
    --------
    Two robots facing +x with ω_max Δt = 18°: the first is pushed along +y, turns the full 18° and keeps
    cos 72° of its speed; the second is pushed straight ahead and keeps all of it.

    >>> speed, turn_rate, (c, s) = steer(np.array([1.0, 1.0]), np.array([0.0, 0.0]),
    ...                                  np.array([[0.0, 1.0], [2.0, 0.0]]), np.array([np.pi, np.pi]), 0.1,
    ...                                  np.array([1.0, 1.0]))
    >>> speed.round(4).tolist(), turn_rate.round(4).tolist(), c.round(4).tolist(), s.round(4).tolist()
    ([0.309, 1.0], [3.1416, 0.0], [0.9511, 1.0], [0.309, 0.0])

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
