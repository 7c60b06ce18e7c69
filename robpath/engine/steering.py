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


def desired_turn(heading: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Δθ* = atan2(F_lr, F_fr) ∈ (−π, π]; 0 where the force is zero. heading (N,) [rad], force (N, 2) → (N,)."""
    cos_h, sin_h = np.cos(heading), np.sin(heading)
    f_front = force[:, 0] * cos_h + force[:, 1] * sin_h
    f_left = -force[:, 0] * sin_h + force[:, 1] * cos_h
    return np.arctan2(f_left, f_front)


def steer(heading: np.ndarray, force: np.ndarray, max_turn_rate: np.ndarray, dt: float, speed_cap: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One steering step: turn first (as in (A2)), then the speed.

    heading (N,) [rad]; force (N, 2); max_turn_rate (N,) [rad/s]; speed_cap (N,) [m/s], already the minimum of
    v_max, k_v|F|, ρ_g/Δt and the clearance cap. Returns (new heading (N,), speed (N,) [m/s], turn rate (N,) [rad/s]).
    """
    want = desired_turn(heading, force)
    limit = max_turn_rate * dt
    turn = np.clip(want, -limit, limit)
    residual = want - turn
    speed = speed_cap * np.maximum(0.0, np.cos(residual))
    return wrap_angle(heading + turn), speed, turn / dt
