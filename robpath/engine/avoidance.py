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


def avoidance_half_planes(robot: np.ndarray, rel_pos: np.ndarray, rel_vel: np.ndarray, own_vel: np.ndarray,
                          combined_radius: np.ndarray, share: np.ndarray, horizon: float) -> HalfPlanes:
    """The half-planes of ``robot`` (P,) against its neighbours, each pair one row.

    rel_pos (P, 2) [m]: neighbour minus robot; rel_vel (P, 2) [m/s]: robot minus neighbour; own_vel (P, 2)
    [m/s]: the robot's current velocity; combined_radius (P,) [m]: the sum of the radii; share (P,): the part of
    the avoidance the robot takes (½ against a robot that avoids too, 1 otherwise); horizon τ [s] > 0.
    Pairs already in contact (centres within the combined radius) get no half-plane: the safety cap holds them.
    """
    px, py = rel_pos[:, 0], rel_pos[:, 1]
    dist_sq = px * px + py * py
    radius = combined_radius
    apart = dist_sq > radius * radius
    if not apart.all():
        keep = np.flatnonzero(apart)
        robot, rel_pos, rel_vel, own_vel = robot[keep], rel_pos[keep], rel_vel[keep], own_vel[keep]
        radius, share, dist_sq = radius[keep], share[keep], dist_sq[keep]
        px, py = rel_pos[:, 0], rel_pos[:, 1]
    vx, vy = rel_vel[:, 0], rel_vel[:, 1]
    # w: the relative velocity seen from the centre of the cut-off disc (rel_pos / τ, radius / τ)
    wx, wy = vx - px / horizon, vy - py / horizon
    w_sq = wx * wx + wy * wy
    w_dot_p = wx * px + wy * py
    on_disc = (w_dot_p < 0.0) & (w_dot_p * w_dot_p > radius * radius * w_sq)
    w_len = np.sqrt(np.maximum(w_sq, 1e-300))
    # nearest edge on the cut-off disc: u along w, to the disc's rim
    disc_ux = (radius / horizon - w_len) * wx / w_len
    disc_uy = (radius / horizon - w_len) * wy / w_len
    disc_nx, disc_ny = wx / w_len, wy / w_len
    # nearest edge on a leg of the cone: the leg on w's side of rel_pos (the right one on a tie, so that two
    # robots met exactly head on both step to their right)
    leg = np.sqrt(np.maximum(dist_sq - radius * radius, 0.0))
    left = px * wy - py * wx > 0.0
    side = np.where(left, 1.0, -1.0)
    dx = (px * leg - side * py * radius) / dist_sq
    dy = (side * px * radius + py * leg) / dist_sq
    dx, dy = side * dx, side * dy
    along = vx * dx + vy * dy
    leg_ux, leg_uy = along * dx - vx, along * dy - vy
    # the normal points out of the cone: the leg direction turned a quarter (to its left on the left leg)
    leg_nx, leg_ny = -dy, dx
    ux = np.where(on_disc, disc_ux, leg_ux)
    uy = np.where(on_disc, disc_uy, leg_uy)
    nx = np.where(on_disc, disc_nx, leg_nx)
    ny = np.where(on_disc, disc_ny, leg_ny)
    # v·n ≥ (v_own + s·u)·n, written as −v·n ≤ allow
    allow = -((own_vel[:, 0] + share * ux) * nx + (own_vel[:, 1] + share * uy) * ny)
    return HalfPlanes(robot, np.stack((nx, ny), axis=1), allow)
