"""Attractive, classic (Khatib) and modified (Ge & Cui) repulsive potentials and forces: pure functions.

Notation (``docs/model.md`` §1–§2): clearance ρ, influence distance ρ0, k = 1/ρ − 1/ρ0,
target distance ρ_g, target factor (ρ_g / L_g)^n. Every force is −∇U of the matching potential.
Shapes: P interaction pairs or N points; vectors are (·, 2) [m]. A clearance below ε = EPS_FRACTION·ρ0 is
clipped to ε, so contact gives a large but finite force; "no interaction" is exactly 0.
"""

from __future__ import annotations

import numpy as np

from robpath.engine.geometry import TINY, scale_rows

EPS_FRACTION = 0.01     # ε = 0.01·ρ0: clipping changes behaviour only within ε of contact


def _norm(v: np.ndarray) -> np.ndarray:
    return np.hypot(v[..., 0], v[..., 1])


def attractive_potential(rho_g: np.ndarray, delta: float, m: float) -> np.ndarray:
    """U_att = ½ δ ρ_g^m (``docs/model.md`` §2.1).

    Parameters
    ----------
    rho_g : array_like, shape (N,)
        Distances to the targets [m].
    delta : float
        Attractive gain δ.
    m : float
        Exponent (2: the linear spring).

    Returns
    -------
    ndarray, shape (N,)

    Examples
    --------
    >>> attractive_potential(np.array([0.0, 2.0]), delta=1.0, m=2).tolist()
    [0.0, 2.0]
    """
    return 0.5 * delta * np.asarray(rho_g, dtype=float) ** m


def attractive_force(to_goal: np.ndarray, delta: float, m: float) -> np.ndarray:
    """F_att = (m/2) δ ρ_g^(m−1) n_RG, which is δ (q_g − q) for m = 2 (``docs/model.md`` §2.1).

    Parameters
    ----------
    to_goal : array_like, shape (N, 2)
        q_g − q [m].
    delta, m : float
        Gain δ and exponent m of ``attractive_potential``.

    Returns
    -------
    ndarray, shape (N, 2)
        Zero at the goal itself (the cone m = 1 has no gradient there).

    Examples
    --------
    >>> attractive_force(np.array([[3.0, 4.0]]), delta=0.5, m=2).tolist()
    [[1.5, 2.0]]
    >>> attractive_force(np.array([[0.0, 0.0]]), delta=1.0, m=1).tolist()
    [[0.0, 0.0]]
    """
    to_goal = np.asarray(to_goal, dtype=float)
    if m == 2:
        return delta * to_goal
    rho = _norm(to_goal)
    scale = np.zeros_like(rho)
    ok = rho > TINY
    scale[ok] = 0.5 * m * delta * rho[ok] ** (m - 2)
    return scale_rows(scale, to_goal)


def influence(clearance: np.ndarray, rho0: float) -> tuple[np.ndarray, np.ndarray]:
    """k = 1/ρ_eff − 1/ρ0 inside the influence radius, else 0, and ρ_eff = max(ρ, ε) (``docs/model.md`` §2.4).

    Parameters
    ----------
    clearance : ndarray, shape (P,)
        Clearances ρ [m], negative in overlap.
    rho0 : float
        Influence distance ρ0 [m]; ε = EPS_FRACTION·ρ0.

    Returns
    -------
    k, rho_eff : ndarray, shape (P,)

    Examples
    --------
    >>> k, rho_eff = influence(np.array([0.5, 1.0, 3.0, 0.0]), rho0=2.0)
    >>> k.tolist(), rho_eff.tolist()
    ([1.5, 0.5, 0.0, 49.5], [0.5, 1.0, 3.0, 0.02])
    """
    rho_eff = np.maximum(clearance, EPS_FRACTION * rho0)
    k = np.where(clearance <= rho0, 1.0 / rho_eff - 1.0 / rho0, 0.0)
    return k, rho_eff


def target_factor(rho_g: np.ndarray, n: float, length_scale: float) -> np.ndarray:
    """(ρ_g / L_g)^n, the modified repulsion's factor (``docs/model.md`` §2.3).

    Parameters
    ----------
    rho_g : array_like, shape (P,)
        ρ_g [m] of the robot of each interaction pair.
    n : float
        The exponent n.
    length_scale : float
        L_g [m].

    Returns
    -------
    ndarray, shape (P,)

    Examples
    --------
    >>> target_factor(np.array([2.0, 0.5]), n=2, length_scale=1.0).tolist()
    [4.0, 0.25]
    """
    return (np.asarray(rho_g, dtype=float) / length_scale) ** n


def repulsive_potential(clearance: np.ndarray, rho0: float, alpha, rho_g=None, n: float | None = None,
                        length_scale: float = 1.0) -> np.ndarray:
    """Classic ½ α k², or modified ½ α k² (ρ_g/L_g)^n when ``n`` is given (``docs/model.md`` §2.2–§2.3).

    Parameters
    ----------
    clearance : array_like, shape (P,)
        Clearances ρ [m].
    rho0 : float
        Influence distance ρ0 [m].
    alpha : float or array_like, shape (P,)
        Repulsive gain α.
    rho_g : array_like, shape (P,), optional
        Distances to the targets [m]; needed with ``n``.
    n : float, optional
        Exponent of the modified repulsion; None for the classic one.
    length_scale : float
        L_g [m].

    Returns
    -------
    ndarray, shape (P,)
        0 outside the influence distance.

    Examples
    --------
    >>> repulsive_potential(np.array([1.0, 3.0]), rho0=2.0, alpha=1.0).tolist()
    [0.125, 0.0]
    >>> repulsive_potential(np.array([1.0]), rho0=2.0, alpha=1.0, rho_g=np.array([2.0]), n=2).tolist()
    [0.5]
    """
    k, _ = influence(np.asarray(clearance, dtype=float), rho0)
    u = 0.5 * np.asarray(alpha, dtype=float) * k * k
    if n is not None:
        u = u * target_factor(rho_g, n, length_scale)
    return u


def repulsive_force(clearance: np.ndarray, normal: np.ndarray, rho0: float, alpha, *, rho_g=None,
                    goal_unit=None, n: float | None = None, length_scale: float = 1.0) -> np.ndarray:
    """−∇ of ``repulsive_potential`` for robots at the given clearances (``docs/model.md`` §2.2–§2.3).

    Classic (n is None): α k / ρ² · n_OR. Modified: F1 n_OR + F2 n_RG with F1 = α k (ρ_g/L)^n / ρ² and
    F2 = (n/2) α k² ρ_g^(n−1) / L^n; F2 is 0 at the goal itself.

    Parameters
    ----------
    clearance, rho0, alpha, rho_g, n, length_scale
        As for ``repulsive_potential``.
    normal : ndarray, shape (P, 2)
        Unit ∇ρ, n_OR (away from the obstacle).
    goal_unit : ndarray, shape (P, 2), optional
        n_RG, the unit vectors toward the targets; needed with ``n``.

    Returns
    -------
    ndarray, shape (P, 2)

    Examples
    --------
    One unit of clearance inside ρ0 = 2: k = 0.5, so the classic push is α k / ρ² = 0.5; the modified one at
    ρ_g = 2 adds the factor 4 to the push and a pull F2 = (2/2)·0.25·2 = 0.5 toward the goal.

    >>> away, up = np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]])
    >>> repulsive_force(np.array([1.0]), away, rho0=2.0, alpha=1.0).tolist()
    [[0.5, 0.0]]
    >>> repulsive_force(np.array([1.0]), away, 2.0, 1.0, rho_g=np.array([2.0]), goal_unit=up, n=2).tolist()
    [[2.0, 0.5]]
    """
    clearance = np.asarray(clearance, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    k, rho_eff = influence(clearance, rho0)
    push = alpha * k / (rho_eff * rho_eff)
    if n is None:
        return scale_rows(push, normal)
    rho_g = np.asarray(rho_g, dtype=float)
    push = push * target_factor(rho_g, n, length_scale)
    safe_rho_g = np.maximum(rho_g, TINY)       # ρ_g^(n−1) diverges at the goal for n < 1; F2 := 0 there
    pull = np.where(rho_g > TINY, 0.5 * n * alpha * k * k * safe_rho_g ** (n - 1) / length_scale ** n, 0.0)
    return scale_rows(push, normal) + scale_rows(pull, goal_unit)


def vortex_force(force: np.ndarray, normal: np.ndarray, weight) -> np.ndarray:
    """The rotational (vortex) part of a robot–robot repulsion: its push along the normal (max(F·n, 0)), turned
    by +90° and scaled by ``weight`` (scalar or (P,)). force, normal : (P, 2), normal the unit vector away from
    the other robot.

    For a robot heading at the other (motion along −n) +90° of n is its right-hand side, and the other robot's
    normal is −n, so both veer to their own right: every pair passes on the same side and a crowd circulates
    like a roundabout instead of meeting head-on. The term is perpendicular to the line of centres, so it does
    no work against the repulsion and adds no equilibrium on that line (``docs/crowds.md`` §2).

    Parameters
    ----------
    force : (P, 2) float
        The repulsive forces.
    normal : (P, 2) float
        Unit vectors away from the other robot.
    weight : float or (P,) float
        The rotational weight (``field.robot_vortex``); 0 gives no rotation.

    Returns
    -------
    (P, 2) float
        The rotational part, to be added to ``force``.

    Examples
    --------
    >>> vortex_force(np.array([[2.0, 0.0]]), np.array([[1.0, 0.0]]), 4.0)
    array([[-0.,  8.]])
    """
    push = force[:, 0] * normal[:, 0] + force[:, 1] * normal[:, 1]
    push = np.maximum(push, 0.0) * weight
    return np.column_stack([-push * normal[:, 1], push * normal[:, 0]])


def repulsion_sum(rows: np.ndarray, clearance: np.ndarray, normal: np.ndarray, rho0: float, alpha, n_rows: int, *,
                  rho_g=None, goal_unit=None, n: float | None = None, length_scale: float = 1.0,
                  vortex=None) -> np.ndarray:
    """The repulsion of many interaction pairs summed per robot (or sample point): the one force sum of the
    engine's step and of the field map (``docs/model.md`` §2).

    Parameters
    ----------
    rows : ndarray of int, shape (P,)
        The row (robot or sample point) each pair pushes, in ``range(n_rows)``.
    clearance, normal, rho0, alpha, rho_g, goal_unit, n, length_scale
        Per pair, as for ``repulsive_force``.
    n_rows : int
        Rows of the result.
    vortex : float or ndarray, shape (P,), optional
        The rotational weight of ``vortex_force`` added to every pair's push (robot–robot pairs); None: none.

    Returns
    -------
    ndarray, shape (n_rows, 2)
        Σ over the pairs of each row, in pair order (so the sum is the same bit for bit wherever it is taken).

    Examples
    --------
    Two pairs push row 0 (the classic push 0.5 of ``repulsive_force``, once along +x, once along +y); row 1
    has none.

    >>> rows, normal = np.array([0, 0]), np.array([[1.0, 0.0], [0.0, 1.0]])
    >>> repulsion_sum(rows, np.array([1.0, 1.0]), normal, 2.0, 1.0, 2).tolist()
    [[0.5, 0.5], [0.0, 0.0]]
    """
    push = repulsive_force(clearance, normal, rho0, alpha, rho_g=rho_g, goal_unit=goal_unit, n=n,
                           length_scale=length_scale)
    if vortex is not None:
        push = push + vortex_force(push, normal, vortex)
    out = np.empty((n_rows, 2))
    out[:, 0] = np.bincount(rows, weights=push[:, 0], minlength=n_rows)
    out[:, 1] = np.bincount(rows, weights=push[:, 1], minlength=n_rows)
    return out
