"""Reciprocal avoidance between robots: the half-planes of velocities that keep two robots apart for a horizon.

The construction is that of optimal reciprocal collision avoidance (van den Berg, Guy, Lin & Manocha, 2011):
the relative velocities that bring two discs into contact within the horizon τ form a truncated cone, the
velocity obstacle; u is the smallest change of the relative velocity that leaves it (or, outside it, reaches its
edge), and a robot that takes the share s of the avoidance keeps to the half-plane through v + s·u whose normal
is u's direction. Two robots that each take half are apart for τ between them; a robot facing one that does not
avoid (parked, standing, or one it gives way to) takes the whole. ``docs/crowds.md`` §11 says how RobPath uses
it: as more constraints of the nearest allowed velocity, with the field's steering as the preferred velocity.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class HalfPlanes(NamedTuple):
    """P half-planes −v·n ≤ allow of the velocity v [m/s] of ``robot``, the form of the safety cap's contacts.

    robot (P,) intp; normal (P, 2) unit; allow (P,) [m/s], which may be negative: unlike a contact's, a
    half-plane of avoidance need not hold v = 0 (a robot met head on must step aside, not just stop)."""

    robot: np.ndarray
    normal: np.ndarray
    allow: np.ndarray


def least_change(rel_pos: np.ndarray, rel_vel: np.ndarray, combined_radius: np.ndarray,
                 horizon: float) -> tuple[np.ndarray, np.ndarray]:
    """(change (P,) [m/s], normal (P, 2)) of P robot pairs (a, b) apart: the smallest change u of the relative
    velocity that takes it to the edge of the velocity obstacle is change · normal, with normal the edge's outward
    unit normal (on a leg of the cone, u is the relative velocity's part across the leg; on the cut-off disc, the
    way out along its radius).

    rel_pos (P, 2) [m]: b minus a; rel_vel (P, 2) [m/s]: a's velocity minus b's; combined_radius (P,) [m], less
    than each pair's distance; horizon τ [s] > 0. Seen from b the normal is negated and the change the same.
    """
    px, py = rel_pos[:, 0], rel_pos[:, 1]
    vx, vy = rel_vel[:, 0], rel_vel[:, 1]
    radius = combined_radius
    dist_sq = px * px + py * py
    # w: the relative velocity seen from the centre of the cut-off disc (rel_pos / τ, radius / τ)
    wx, wy = vx - px / horizon, vy - py / horizon
    w_sq = wx * wx + wy * wy
    w_dot_p = wx * px + wy * py
    on_disc = (w_dot_p < 0.0) & (w_dot_p * w_dot_p > radius * radius * w_sq)
    w_len = np.sqrt(np.maximum(w_sq, 1e-300))
    # a leg of the cone, direction (dx, dy): the one on w's side of rel_pos (the right one on a tie, so that two
    # robots met exactly head on both step to their right); its outward normal is (−dy, dx)
    side_leg = np.sqrt(np.maximum(dist_sq - radius * radius, 0.0)) * (2.0 * (px * wy - py * wx > 0.0) - 1.0)
    dx = (px * side_leg - py * radius) / dist_sq
    dy = (px * radius + py * side_leg) / dist_sq
    nx = np.where(on_disc, wx / w_len, -dy)
    ny = np.where(on_disc, wy / w_len, dx)
    change = np.where(on_disc, radius / horizon - w_len, -(vx * nx + vy * ny))
    return change, np.stack((nx, ny), axis=1)


def half_planes(robot: np.ndarray, own_vel: np.ndarray, change: np.ndarray, normal: np.ndarray,
                share: np.ndarray) -> HalfPlanes:
    """The half-planes of ``robot`` (P,) that take the share (P,) of the changes u = change · normal
    (``least_change``): v·n ≥ (v_own + s·u)·n, written as −v·n ≤ allow = −v_own·n − s·change; own_vel (P, 2)
    [m/s]."""
    allow = -(own_vel[:, 0] * normal[:, 0] + own_vel[:, 1] * normal[:, 1]) - share * change
    return HalfPlanes(robot, normal, allow)

