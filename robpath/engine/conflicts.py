"""The Petri-net conflict resolver (Task 1–Task 6): the marking as arrays and one synchronous update per step.

Places P1..P6 hold one token per robot (its colour is the robot index); the auxiliary place K holds the pair
records ⟨winner, loser, created, swaps, since, keys⟩ as one :class:`PairRecords`. Every step,
:meth:`ConflictNet.update` evaluates the predicates once on the continuous state (positions and velocities at
the start of the step) and runs the phase table :attr:`ConflictNet.PHASES`, one method per phase, in the order
T9, T4, T4', T8, T5/T6, T3/T3', T7, T2, T1. Each token fires at most once per step; marking-dependent guards
(``free``, ``near_pair``) see the marking left by the earlier phases, and transitions of one phase see the
marking at the start of that phase. See ``docs/model.md`` §5.

Everything is vectorised over robots and candidate pairs; the only loops are over the phases and over the
rounds of the T3 matching.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from robpath.engine.constants import PROGRESS_WINDOW
from robpath.engine.geometry import first_of_each
from robpath.errors import ScenarioError
from robpath.model.params import PRIORITY_RULES, ConflictParams

__all__ = [
    "Place",
    "Transition",
    "ConflictSettings",
    "ConflictNet",
    "PairGeometry",
    "PairRecords",
    "closest_approach",
    "pair_geometry",
    "greedy_matching",
    "priority_keys",
    "REL_SPEED_EPS",
    "STATIC_SPEED_TOL",
]

#: Squared relative speed [m²/s²] below which two robots count as moving together: t* is then 0 and d_min is
#: the current distance. Dividing by a smaller |Δv|² would only amplify rounding noise.
REL_SPEED_EPS = 1e-18

#: Speed [m/s] a held robot may show and still count as static (``docs/model.md`` §5.5, invariant 4).
STATIC_SPEED_TOL = 1e-12

#: The net's timeouts in seconds (``docs/model.md`` §5: 200, 200 and 60 steps of 0.05 s), counted in steps of the run's Δt.
REFERENCE_DT = 0.05
T_NEG_S = 200 * REFERENCE_DT       # a pair record times out after this long (T4)
T_WAIT_S = 200 * REFERENCE_DT      # a Task 6 wait ends after this long (T8)
PROGRESS_S = 60 * REFERENCE_DT     # W: a winner without progress this long swaps with its loser (T4')

#: Slack [m] of the overlap check in :meth:`ConflictNet.check_invariants` (``docs/model.md`` §5.5, invariant 5).
OVERLAP_TOL = 1e-9


class Place(enum.IntEnum):
    """Token place of each robot (the value stored in :attr:`ConflictNet.place`)."""

    TASK1_WAIT_START = 0  # P1: waiting for start; also parked after arrival (static)
    TASK2_MOVING = 1  # P2: field motion
    TASK3_CONFLICT = 2  # P3: conflict detected; field motion for this one step
    TASK4_NEGOTIATING = 3  # P4: in a pair record; the winner moves, the loser is static
    TASK5_CHECKING = 4  # P5: field motion, dwelling before checking for new conflicts
    TASK6_WAITING = 5  # P6: static, waiting for a record to disappear


class Transition(enum.IntEnum):
    """The transition a token fired in the last update (stored in :attr:`ConflictNet.fired`; -1 for none).

    T4' (swap) moves no token, so it never appears here; it is counted in ``counters["swaps"]``.
    """

    T1_START = 1
    T2_DETECT = 2
    T3_NEGOTIATE = 3
    T3_DROP = 4  # T3'
    T4_RESOLVE = 5
    T5_FREE = 6
    T6_AGAIN = 7
    T7_WAIT = 8
    T8_RESUME = 9
    T9_ARRIVE = 10


_P1 = np.int8(Place.TASK1_WAIT_START)
_P2 = np.int8(Place.TASK2_MOVING)
_P3 = np.int8(Place.TASK3_CONFLICT)
_P4 = np.int8(Place.TASK4_NEGOTIATING)
_P5 = np.int8(Place.TASK5_CHECKING)
_P6 = np.int8(Place.TASK6_WAITING)

_COUNTER_NAMES = (
    "detected",  # T2 firings (tokens)
    "negotiated",  # T3 firings (pairs)
    "waits",  # T7 firings (tokens)
    "resolved",  # T4 firings (records), timeouts included
    "swaps",  # T4' firings (records)
    "timeouts",  # T4 firings whose only true guard was age > t_neg (records)
    "wait_timeouts",  # T8 firings whose only true guard was wait age > t_wait (tokens)
    "dropped",  # T3' firings (tokens)
    "resumed",  # T8 firings (tokens)
    "freed",  # T5 firings (tokens)
    "again",  # T6 firings (tokens)
    "arrivals",  # T9 firings (tokens)
    "starts",  # T1 firings (tokens)
)


def _positive_int(value, name: str, minimum: int) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ScenarioError(f"expected an integer >= {minimum}, got {value!r}", path=f"conflicts.{name}")


def _nonnegative_float(value, name: str, strictly_positive: bool = False) -> None:
    ok = isinstance(value, (int, float, np.floating)) and not isinstance(value, bool) and np.isfinite(value)
    ok = ok and (value > 0 if strictly_positive else value >= 0)
    if not ok:
        bound = "> 0" if strictly_positive else ">= 0"
        raise ScenarioError(f"expected a finite number {bound}, got {value!r}", path=f"conflicts.{name}")


@dataclass(frozen=True)
class ConflictSettings:
    """Tunable numbers of the conflict resolver.

    priority : one of ``PRIORITY_RULES`` (``closer-to-target`` | ``lower-id`` | ``farther-from-target``)
    horizon : look-ahead T_h of the constant-velocity closest approach [s], > 0
    margin : safety margin m [m] in d_safe = r_i + r_j + m; None means the larger radius of the pair
    rho0 : robot influence distance, rim to rim [m]; the conflict radius is R_c = rho0 + r_i + r_j
    hysteresis_factor : h = factor · max(r_i, r_j) [-]; clear() needs d_min >= d_safe + h
    t_neg : age [steps] after which a pair record times out (T4)
    t_wait : wait age [steps] after which a Task-6 robot resumes anyway (T8)
    progress_window : W [steps] of no progress of a winner before T4' swaps the pair
    max_swaps : S_max, the most swaps of one record
    min_dwell : steps a robot stays in P5 before T5/T6 may fire (damps detect/resolve livelock)
    give_way : True: a loser in P4 and a waiter in P6 give way instead of standing still: they may move, but
      never toward the robots they wait for (the waits-for edges); False: they stand still (the paper)
    """

    priority: str = "closer-to-target"
    horizon: float = 2.0
    margin: float | None = None
    rho0: float = 1.0
    hysteresis_factor: float = 0.5
    t_neg: int = 200
    t_wait: int = 200
    progress_window: int = PROGRESS_WINDOW
    max_swaps: int = 2
    min_dwell: int = 3
    give_way: bool = True

    def __post_init__(self) -> None:
        if self.priority not in PRIORITY_RULES:
            raise ScenarioError(
                f"expected one of {', '.join(PRIORITY_RULES)}, got {self.priority!r}", path="conflicts.priority"
            )
        _nonnegative_float(self.horizon, "horizon", strictly_positive=True)
        if self.margin is not None:
            _nonnegative_float(self.margin, "margin")
        _nonnegative_float(self.rho0, "rho0")
        _nonnegative_float(self.hysteresis_factor, "hysteresis_factor")
        _positive_int(self.t_neg, "t_neg", 1)
        _positive_int(self.t_wait, "t_wait", 1)
        _positive_int(self.progress_window, "progress_window", 1)
        _positive_int(self.max_swaps, "max_swaps", 0)
        _positive_int(self.min_dwell, "min_dwell", 0)

    @classmethod
    def from_params(cls, params: ConflictParams, robot_rho0: float, dt: float = REFERENCE_DT) -> ConflictSettings:
        """Settings from the scenario's ``conflicts:`` block, ``field.robot_rho0`` [m] and the step dt [s].

        The timeouts and the progress window are fixed in seconds (T_NEG_S, T_WAIT_S, PROGRESS_S) and counted
        in steps of dt, so a wait lasts as long whatever the step: at dt = 0.05 s they are 200, 200 and 60 steps.
        ``params.enabled`` is not part of the settings: when it is False the Simulation does not run the net.
        """
        def steps(seconds: float) -> int:
            return max(1, int(round(seconds / float(dt))))

        return cls(priority=params.priority, horizon=float(params.horizon), margin=params.margin,
                   rho0=float(robot_rho0), give_way=bool(params.give_way), t_neg=steps(T_NEG_S),
                   t_wait=steps(T_WAIT_S), progress_window=steps(PROGRESS_S))


class PairGeometry(NamedTuple):
    """Predicate inputs for P robot pairs (i, j); every field is (P,) float [m] unless stated.

    dist : |p_j − p_i|; d_min : constant-velocity closest approach within the horizon; t_star : its time [s];
    r_c : conflict radius rho0 + r_i + r_j; d_safe : r_i + r_j + m; hysteresis : h;
    approach_dot : Δp·Δv [m²/s] (> 0 means separating)
    """

    dist: np.ndarray
    d_min: np.ndarray
    t_star: np.ndarray
    r_c: np.ndarray
    d_safe: np.ndarray
    hysteresis: np.ndarray
    approach_dot: np.ndarray

    def conflict(self) -> np.ndarray:
        """(P,) bool: |Δp| ≤ R_c and d_min < d_safe."""
        return (self.dist <= self.r_c) & (self.d_min < self.d_safe)

    def clear(self) -> np.ndarray:
        """(P,) bool: |Δp| > R_c, or d_min ≥ d_safe + h, or separating (Δp·Δv > 0 and |Δp| ≥ d_safe)."""
        separating = (self.approach_dot > 0.0) & (self.dist >= self.d_safe)
        return (self.dist > self.r_c) | (self.d_min >= self.d_safe + self.hysteresis) | separating


def _closest_approach_xy(dpx, dpy, dvx, dvy, horizon: float):
    """closest_approach on separate x and y components (P,) each; returns d_min, t*, Δp·Δv."""
    dot = dpx * dvx + dpy * dvy
    dv2 = dvx * dvx + dvy * dvy
    moving = dv2 > REL_SPEED_EPS
    t_star = -dot / np.where(moving, dv2, 1.0)
    np.clip(t_star, 0.0, horizon, out=t_star)
    t_star *= moving                       # 0 without relative motion (−dot/1 is finite, so no NaN here)
    cx = dpx + t_star * dvx
    cy = dpy + t_star * dvy
    return np.sqrt(cx * cx + cy * cy), t_star, dot


def closest_approach(dp: np.ndarray, dv: np.ndarray, horizon: float) -> tuple[np.ndarray, np.ndarray]:
    """Constant-velocity closest approach of pairs within ``horizon``.

    dp : (P, 2) float [m], p_j − p_i; dv : (P, 2) float [m/s], v_j − v_i; horizon : T [s]
    Returns d_min (P,) [m] = |dp + t* dv| and t* (P,) [s] = clamp(−dp·dv/|dv|², 0, T); t* = 0 when |dv|² is
    below REL_SPEED_EPS (no relative motion, so the distance never changes).
    """
    dp = np.asarray(dp, dtype=float)
    dv = np.asarray(dv, dtype=float)
    d_min, t_star, _ = _closest_approach_xy(dp[:, 0], dp[:, 1], dv[:, 0], dv[:, 1], horizon)
    return d_min, t_star


def pair_geometry(pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, i: np.ndarray, j: np.ndarray,
                  settings: ConflictSettings) -> PairGeometry:
    """Predicate inputs for the pairs (i[k], j[k]).

    pos : (N, 2) float [m]; vel : (N, 2) float [m/s]; radius : (N,) float [m]; i, j : (P,) int robot indices.
    Swapping i and j negates Δp and Δv, which leaves every field bit-for-bit unchanged (the predicates are
    exactly symmetric).
    """
    # Gathering per component keeps the temporaries 1-D and contiguous: at 10^4 robots the gathers are
    # most of the cost of an update.
    x, y = pos[:, 0], pos[:, 1]
    u, w = vel[:, 0], vel[:, 1]
    dpx = x.take(j) - x.take(i)
    dpy = y.take(j) - y.take(i)
    d_min, t_star, dot = _closest_approach_xy(dpx, dpy, u.take(j) - u.take(i), w.take(j) - w.take(i),
                                              settings.horizon)
    ri, rj = radius.take(i), radius.take(j)
    r_sum = ri + rj
    r_max = np.maximum(ri, rj)
    margin = r_max if settings.margin is None else settings.margin
    return PairGeometry(
        dist=np.sqrt(dpx * dpx + dpy * dpy),
        d_min=d_min,
        t_star=t_star,
        r_c=settings.rho0 + r_sum,
        d_safe=r_sum + margin,
        hysteresis=settings.hysteresis_factor * r_max,
        approach_dot=dot,
    )


def priority_keys(rule: str, rho_g: np.ndarray) -> np.ndarray:
    """(N,) float primary priority key: smaller wins, ties go to the lower robot index.

    rule : one of PRIORITY_RULES; rho_g : (N,) float [m] distance of each robot to its own target.
    """
    if rule == "closer-to-target":
        return np.asarray(rho_g, dtype=float).copy()
    if rule == "farther-from-target":
        return -np.asarray(rho_g, dtype=float)
    if rule == "lower-id":
        return np.zeros(len(rho_g))
    raise ScenarioError(f"expected one of {', '.join(PRIORITY_RULES)}, got {rule!r}", path="conflicts.priority")


def greedy_matching(n_robots: int, i: np.ndarray, j: np.ndarray, d_min: np.ndarray,
                    t_star: np.ndarray) -> np.ndarray:
    """Greedy maximal matching of candidate pairs in the order (d_min, t*, min id, max id).

    n_robots : N; i, j : (P,) int robot indices of the pairs (i ≠ j); d_min : (P,) [m]; t_star : (P,) [s].
    Returns the indices (into the P pairs) of the accepted pairs, in rank order.

    The sequential rule "walk the sorted list and accept a pair when both robots are still unmatched" is
    computed in rounds: a pair is accepted when it is the best-ranked remaining pair of both its robots
    (locally dominant). For a strict order the two give the same matching: the best remaining pair overall
    is always locally dominant, and a locally dominant pair can never be blocked by an earlier pair, since
    every earlier pair touching it has already been removed. Rounds are few in practice; each is vectorised.
    """
    i = np.asarray(i, dtype=np.intp)
    j = np.asarray(j, dtype=np.intp)
    n_pairs = len(i)
    if n_pairs == 0:
        return np.empty(0, dtype=np.intp)
    lo = np.minimum(i, j)
    hi = np.maximum(i, j)
    # The pair index is the last key so that duplicate pairs still get a strict order.
    order = np.lexsort((np.arange(n_pairs), hi, lo, t_star, d_min))
    a = lo[order]
    b = hi[order]
    alive = np.arange(n_pairs, dtype=np.intp)  # positions in rank order, kept sorted
    matched = np.zeros(n_robots, dtype=bool)
    accepted: list[np.ndarray] = []
    best = np.empty(n_robots, dtype=np.intp)
    while alive.size:
        aa = a[alive]
        bb = b[alive]
        best[aa] = n_pairs
        best[bb] = n_pairs
        np.minimum.at(best, aa, alive)
        np.minimum.at(best, bb, alive)
        dominant = (best[aa] == alive) & (best[bb] == alive)
        won = alive[dominant]
        accepted.append(won)
        matched[a[won]] = True
        matched[b[won]] = True
        alive = alive[~(matched[aa] | matched[bb])]
    return order[np.sort(np.concatenate(accepted))]


@dataclass(slots=True, eq=False)
class PairRecords:
    """The auxiliary place K: one row per pair record ⟨w, l, created, swaps, since, key_w, key_l⟩
    (``docs/model.md`` §5.1). Used as a value: :meth:`keep`, :meth:`append` and :meth:`swapped` return new
    records and leave these as they are. (Not frozen: a frozen dataclass takes several times longer to build,
    and the net builds one or two every step.)

    winner, loser : (K,) intp robot indices; created : (K,) int64, the step of T3 [step]; swaps : (K,) int64,
    the T4' firings so far; since : (K,) int64, the step of creation or of the last swap [step];
    key_winner, key_loser : (K,) float, the priority keys frozen at T3 (smaller wins).

    >>> k = PairRecords.created_at(7, np.array([0, 2]), np.array([1, 3]), np.array([0.5, 1.0]), np.array([2.0, 3.0]))
    >>> k = k.append(PairRecords.empty()).keep(np.array([False, True]))
    >>> len(k), k.winner.tolist(), k.created.tolist()
    (1, [2], [7])
    """

    winner: np.ndarray
    loser: np.ndarray
    created: np.ndarray
    swaps: np.ndarray
    since: np.ndarray
    key_winner: np.ndarray
    key_loser: np.ndarray

    @classmethod
    def empty(cls) -> PairRecords:
        """No records (K = ∅)."""
        index, step, key = np.empty(0, dtype=np.intp), np.empty(0, dtype=np.int64), np.empty(0, dtype=float)
        return cls(index, index, step, step, step, key, key)

    @classmethod
    def created_at(cls, step: int, winner: np.ndarray, loser: np.ndarray, key_winner: np.ndarray,
                   key_loser: np.ndarray) -> PairRecords:
        """New records made by T3 at ``step``: no swaps yet; (k,) arrays each."""
        k = len(winner)
        return cls(winner, loser, np.full(k, step, dtype=np.int64), np.zeros(k, dtype=np.int64),
                   np.full(k, step, dtype=np.int64), key_winner, key_loser)

    def __len__(self) -> int:
        return len(self.winner)

    def columns(self) -> tuple[np.ndarray, ...]:
        """The arrays in field order."""
        return (self.winner, self.loser, self.created, self.swaps, self.since, self.key_winner, self.key_loser)

    def keep(self, rows: np.ndarray) -> PairRecords:
        """The records at ``rows``, a (K,) bool mask or an array of record indices."""
        return PairRecords(*[column[rows] for column in self.columns()])

    def append(self, other: PairRecords) -> PairRecords:
        """These records followed by ``other``'s."""
        return PairRecords(*[np.concatenate((mine, theirs)) for mine, theirs in zip(self.columns(), other.columns())])

    def swapped(self, swap: np.ndarray, step: int) -> PairRecords:
        """T4' on the records where ``swap`` (K,) bool: winner and loser (and their keys) change roles at ``step``."""
        return PairRecords(winner=np.where(swap, self.loser, self.winner),
                           loser=np.where(swap, self.winner, self.loser), created=self.created,
                           swaps=self.swaps + swap, since=np.where(swap, step, self.since),
                           key_winner=np.where(swap, self.key_loser, self.key_winner),
                           key_loser=np.where(swap, self.key_winner, self.key_loser))


class _RecordColumn:
    """``ConflictNet.rec_NAME``: the column NAME of the net's :class:`PairRecords`, to read and to replace."""

    def __set_name__(self, owner, name: str) -> None:
        self.column = name.removeprefix("rec_")

    def __get__(self, net, owner=None):
        return self if net is None else getattr(net.records, self.column)

    def __set__(self, net, value) -> None:
        net.records = replace(net.records, **{self.column: value})


class _NearPairs(NamedTuple):
    """near_pair after T3: each (robot, member) conflicting pair with the robot outside P4 and the member in it.

    robot, member : (M,) intp; near : (N,) bool, near_pair(i); near_a, near_b : (C,) bool over the step's
    conflicting pairs a < b, where a (near_a) or b (near_b) is the robot
    """

    robot: np.ndarray
    member: np.ndarray
    near: np.ndarray
    near_a: np.ndarray
    near_b: np.ndarray


@dataclass(slots=True)
class _StepState:
    """What the phases of one update read: the step, the continuous state at its start (see
    :meth:`ConflictNet.update`), the conflicting pairs a < b with their closest approach d_min, t* (C,) each,
    and near_pair once evaluated after T3."""

    step: int
    pos: np.ndarray
    vel: np.ndarray
    radius: np.ndarray
    rho_g: np.ndarray
    arrived: np.ndarray
    stuck_steps: np.ndarray
    a: np.ndarray
    b: np.ndarray
    d_min: np.ndarray
    t_star: np.ndarray
    near: _NearPairs | None = None


class ConflictNet:
    """The marking of the conflict net for N robots, as arrays, and its synchronous update.

    Per robot (axis 0 is the robot index):
      place : (N,) int8, a ``Place`` value
      partner : (N,) intp, the other member of the robot's record, -1 when not in P4
      winner : (N,) bool, True for the winner of its record
      waits_on : (N,) intp, for P6 robots the record they wait on (named by its current winner), else -1
      entered : (N,) int, the step the robot entered its current place [steps]
      fired : (N,) int8, the ``Transition`` the token fired in the last update, -1 for none
      timed_out : (N,) bool, True for the loser of a record that timed out in the last update (the
        Simulation may make it back off, ``docs/model.md`` §5.5)
      timed_out_with : (N,) intp, the partner of the robot's last record when that record timed out without
        the pair coming clear, else -1
      renegotiated : (N,) bool, True for both members of a record between the same two robots as their last
        one, which timed out (the Simulation's stuck detector then keeps counting, ``docs/crowds.md`` §5)
    records : PairRecords, the records K (axis 0 is the record); ``rec_winner``, ``rec_loser``, ``rec_created``,
      ``rec_swaps``, ``rec_since``, ``rec_key_winner`` and ``rec_key_loser`` name its columns
    counters : dict[str, int], cumulative firing counts (see ``_COUNTER_NAMES``).
    """

    rec_winner = _RecordColumn()
    rec_loser = _RecordColumn()
    rec_created = _RecordColumn()
    rec_swaps = _RecordColumn()
    rec_since = _RecordColumn()
    rec_key_winner = _RecordColumn()
    rec_key_loser = _RecordColumn()

    def __init__(self, n_robots: int, settings: ConflictSettings | None = None):
        if isinstance(n_robots, bool) or not isinstance(n_robots, (int, np.integer)) or n_robots < 0:
            raise ValueError(f"n_robots: expected an integer >= 0, got {n_robots!r}")
        self.n_robots = int(n_robots)
        self.settings = settings if settings is not None else ConflictSettings()
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Every token back in P1, K empty, counters zero, start signal off."""
        n = self.n_robots
        self.place = np.full(n, _P1, dtype=np.int8)
        self.partner = np.full(n, -1, dtype=np.intp)
        self.winner = np.zeros(n, dtype=bool)
        self.waits_on = np.full(n, -1, dtype=np.intp)
        self.entered = np.zeros(n, dtype=np.int64)
        self.fired = np.full(n, -1, dtype=np.int8)
        self.timed_out = np.zeros(n, dtype=bool)
        self.timed_out_with = np.full(n, -1, dtype=np.intp)
        self.renegotiated = np.zeros(n, dtype=bool)
        self.records = PairRecords.empty()
        self.counters = {name: 0 for name in _COUNTER_NAMES}
        self.started = False
        self.last_step: int | None = None
        self.last_pos: np.ndarray | None = None

    @property
    def n_records(self) -> int:
        """|K|, the number of pair records."""
        return len(self.records)

    def start(self) -> None:
        """Raise the start signal. It stays raised until :meth:`reset`: from the next update on, T1 moves
        every P1 robot that has not arrived to P2 (so a parked robot whose target moves away restarts)."""
        self.started = True

    def hold(self) -> np.ndarray:
        """(N,) bool: robots that must not move this step (P1, P6, and the losers in P4)."""
        place = self.place
        return (place == _P1) | (place == _P6) | ((place == _P4) & ~self.winner)

    def standing(self) -> np.ndarray:
        """(N,) bool: robots that stand still this step: the held ones, or with ``give_way`` only those in P1
        (the others held give way along :meth:`waits_for_edges` instead)."""
        if self.settings.give_way:
            return self.place == _P1
        return self.hold()

    # ------------------------------------------------------------------ update
    def update(self, step: int, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, rho_g: np.ndarray,
               arrived: np.ndarray, stuck_steps: np.ndarray, pairs: np.ndarray) -> None:
        """Fire the transitions of one step: run the phases of :attr:`PHASES` in order (T9, T4, T4', T8, T5/T6,
        T3/T3', T7, T2, T1).

        step : int, the step counter [steps], increasing by one per call
        pos : (N, 2) float [m]; vel : (N, 2) float [m/s], the velocities the robots moved with last step
        radius : (N,) float [m]; rho_g : (N,) float [m], distance to own target (priority keys only)
        arrived : (N,) bool; stuck_steps : (N,) int [steps], consecutive steps without net progress
        pairs : (2, P) int, candidate pairs with |p_i − p_j| ≤ max R_c (each unordered pair at most once;
          the orientation does not matter). Pairs farther apart than their R_c are ignored.
        """
        st = self._step_state(step, pos, vel, radius, rho_g, arrived, stuck_steps, pairs)
        self.last_step = st.step
        self.last_pos = st.pos.copy()          # where the robots stood when the marking was decided
        self.fired.fill(-1)
        self.timed_out.fill(False)
        for phase in self.PHASES:
            phase(self, st)

    def _step_state(self, step, pos, vel, radius, rho_g, arrived, stuck_steps, pairs) -> _StepState:
        """The inputs of :meth:`update` checked and converted, with the predicate conflict evaluated once."""
        n = self.n_robots
        pos = np.asarray(pos, dtype=float)
        vel = np.asarray(vel, dtype=float)
        radius = np.asarray(radius, dtype=float)
        arrived = np.asarray(arrived, dtype=bool)
        stuck_steps = np.asarray(stuck_steps)
        pairs = np.asarray(pairs, dtype=np.intp).reshape(2, -1)
        if pos.shape != (n, 2) or vel.shape != (n, 2) or radius.shape != (n,) or arrived.shape != (n,) \
                or stuck_steps.shape != (n,) or np.shape(rho_g) != (n,):
            raise ValueError(
                f"update: expected pos and vel of shape ({n}, 2) and radius, rho_g, arrived, stuck_steps of "
                f"shape ({n},), got {pos.shape}, {vel.shape}, {radius.shape}, {np.shape(rho_g)}, "
                f"{arrived.shape}, {stuck_steps.shape}")
        # Only conflicting pairs are kept, as a < b.
        a = np.minimum(pairs[0], pairs[1])
        b = np.maximum(pairs[0], pairs[1])
        distinct = a != b
        a, b = a.compress(distinct), b.compress(distinct)      # compress: several times faster than a[mask] here
        geo = pair_geometry(pos, vel, radius, a, b, self.settings)
        conflicting = geo.conflict()
        return _StepState(step=int(step), pos=pos, vel=vel, radius=radius, rho_g=rho_g, arrived=arrived,
                          stuck_steps=stuck_steps, a=a.compress(conflicting), b=b.compress(conflicting),
                          d_min=geo.d_min.compress(conflicting), t_star=geo.t_star.compress(conflicting))

    def _move(self, mask: np.ndarray, target: np.int8, transition: Transition, step: int) -> int:
        """Fire ``transition`` for the tokens in ``mask`` (N,) bool: they enter ``target`` at ``step``.
        Returns how many fired."""
        self.place[mask] = target
        self.fired[mask] = transition
        self.entered[mask] = step
        return int(np.count_nonzero(mask))

    def _unfired(self, place: np.int8) -> np.ndarray:
        """(N,) bool: the tokens in ``place`` that have not fired this step."""
        return (self.place == place) & (self.fired < 0)

    def _free(self) -> np.ndarray:
        """(N,) bool: free(j), j in P2, P3 or P5, on the marking as it stands."""
        place = self.place
        return (place == _P2) | (place == _P3) | (place == _P5)

    def _conflict_with_free(self, st: _StepState) -> np.ndarray:
        """(N,) bool: ∃j conflict(i, j) ∧ free(j), free on the marking as it stands."""
        free = self._free()
        out = np.zeros(self.n_robots, dtype=bool)
        out[st.a[free[st.b]]] = True
        out[st.b[free[st.a]]] = True
        return out

    # The phases, in firing order (docs/model.md §5.4). Each takes the step's _StepState; a token fires at most
    # once per step, so a phase only looks at the tokens that have not fired yet.
    def _t9_arrive(self, st: _StepState) -> None:
        """T9 arrive: P2/P5 -> P1 for the robots that arrived."""
        arriving = ((self.place == _P2) | (self.place == _P5)) & st.arrived
        self.counters["arrivals"] += self._move(arriving, _P1, Transition.T9_ARRIVE, st.step)

    def _t4_resolve(self, st: _StepState) -> None:
        """T4 resolve: records that are clear or older than t_neg leave K and release both robots to P5."""
        if not self.n_records:
            return
        n, records = self.n_robots, self.records
        rw, rl = records.winner, records.loser
        clear = pair_geometry(st.pos, st.vel, st.radius, rw, rl, self.settings).clear()
        too_old = (st.step - records.created) > self.settings.t_neg
        done = clear | too_old
        if not done.any():
            return
        members = np.concatenate((rw[done], rl[done]))
        released = np.zeros(n, dtype=bool)
        released[members] = True
        self._move(released, _P5, Transition.T4_RESOLVE, st.step)
        stale = done & ~clear               # timed out without the pair coming clear
        self.timed_out_with[members] = -1
        self.timed_out_with[rw[stale]] = rl[stale]
        self.timed_out_with[rl[stale]] = rw[stale]
        self.renegotiated[members] = False
        self.partner[members] = -1
        self.winner[members] = False
        self.timed_out[rl[stale]] = True
        self.counters["resolved"] += int(np.count_nonzero(done))
        self.counters["timeouts"] += int(np.count_nonzero(too_old & ~clear))
        self.records = records.keep(~done)

    def _t4prime_swap(self, st: _StepState) -> None:
        """T4' swap: a winner without progress for W steps (counted since it became the winner) hands over to
        its loser, at most S_max times per record. No token moves."""
        if not self.n_records:
            return
        s, records = self.settings, self.records
        blocked = np.minimum(st.stuck_steps[records.winner], st.step - records.since) >= s.progress_window
        swap = blocked & (records.swaps < s.max_swaps)
        if not swap.any():
            return
        old_w, old_l = records.winner[swap], records.loser[swap]
        self.records = records.swapped(swap, st.step)
        self.winner[old_w] = False
        self.winner[old_l] = True
        # Waiters name a record by its winner; rename theirs so T8 still finds it.
        rename = np.arange(self.n_robots)
        rename[old_w] = old_l
        waiting = self.place == _P6
        self.waits_on[waiting] = rename[self.waits_on[waiting]]
        self.counters["swaps"] += int(np.count_nonzero(swap))

    def _t8_resume(self, st: _StepState) -> None:
        """T8 resume: P6 -> P2 when the awaited record is gone or the wait is older than t_wait."""
        waiting = self._unfired(_P6)
        if not waiting.any():
            return
        place = self.place
        awaited = np.where(waiting, self.waits_on, 0)
        present = waiting & (awaited >= 0) & (place[awaited] == _P4) & self.winner[awaited]
        too_long = waiting & ((st.step - self.entered) > self.settings.t_wait)
        resume = waiting & (~present | too_long)
        self.counters["wait_timeouts"] += int(np.count_nonzero(resume & present))
        self.counters["resumed"] += self._move(resume, _P2, Transition.T8_RESUME, st.step)
        self.waits_on[resume] = -1

    def _t5_t6_free_or_again(self, st: _StepState) -> None:
        """T5 free / T6 again: P5 robots past their dwell leave to P3 on a conflict with a free robot, else P2."""
        checking = self._unfired(_P5) & ((st.step - self.entered) >= self.settings.min_dwell)
        if not checking.any():
            return
        again = checking & self._conflict_with_free(st)
        self.counters["again"] += self._move(again, _P3, Transition.T6_AGAIN, st.step)
        self.counters["freed"] += self._move(checking & ~again, _P2, Transition.T5_FREE, st.step)

    def _t3_negotiate_or_drop(self, st: _StepState) -> None:
        """T3 negotiate / T3' drop, on the P3 robots that have not fired this step: the matched conflicting pairs
        enter K, and the P3 robots left without a conflict with a free robot go back to P2."""
        eligible = self._unfired(_P3)
        if not eligible.any():
            return
        has_free = self._conflict_with_free(st)  # T3' sees the marking at the start of this phase
        both = eligible[st.a] & eligible[st.b]
        if both.any():
            pa, pb = st.a[both], st.b[both]
            chosen = greedy_matching(self.n_robots, pa, pb, st.d_min[both], st.t_star[both])
            self._negotiate(st.step, pa[chosen], pb[chosen], st.rho_g)
        drop = eligible & (self.place == _P3) & ~has_free
        self.counters["dropped"] += self._move(drop, _P2, Transition.T3_DROP, st.step)

    def _near_pair(self, st: _StepState) -> None:
        """near_pair (a predicate, no transition): evaluated on the records as they stand after T3, and shared by
        T7 and T2 (T7 does not touch K)."""
        in_pair = self.place == _P4
        a, b = st.a, st.b
        near_a = in_pair[b] & ~in_pair[a]  # robot a is near the record of b
        near_b = in_pair[a] & ~in_pair[b]
        robot = np.concatenate((a[near_a], b[near_b]))
        near = np.zeros(self.n_robots, dtype=bool)
        near[robot] = True
        st.near = _NearPairs(robot=robot, member=np.concatenate((b[near_a], a[near_b])), near=near, near_a=near_a,
                             near_b=near_b)

    def _t7_wait(self, st: _StepState) -> None:
        """T7 wait: P2/P3 robots near a pair become static, waiting on the closest-approaching record."""
        near = st.near
        place = self.place
        wait = ((place == _P2) | (place == _P3)) & (self.fired < 0) & near.near
        if not wait.any():
            return
        sel = wait[near.robot]
        robots, members = near.robot[sel], near.member[sel]
        d = np.concatenate((st.d_min[near.near_a], st.d_min[near.near_b]))[sel]
        pick = first_of_each(robots, d, members)
        robots, members = robots[pick], members[pick]
        self.waits_on[robots] = np.where(self.winner[members], members, self.partner[members])
        self.counters["waits"] += self._move(wait, _P6, Transition.T7_WAIT, st.step)

    def _t2_detect(self, st: _StepState) -> None:
        """T2 detect: P2 -> P3 on a conflict with a free robot, unless near a pair."""
        detect = self._unfired(_P2) & ~st.near.near
        if detect.any():
            detect &= self._conflict_with_free(st)
            self.counters["detected"] += self._move(detect, _P3, Transition.T2_DETECT, st.step)

    def _t1_start(self, st: _StepState) -> None:
        """T1 start: P1 -> P2 for the robots that have not arrived, once the start signal is raised."""
        if self.started:
            start = self._unfired(_P1) & ~st.arrived
            self.counters["starts"] += self._move(start, _P2, Transition.T1_START, st.step)

    #: The phase table: one update runs these in order (``docs/model.md`` §5.4). Marking-dependent guards (free,
    #: near_pair) see the marking left by the earlier phases.
    PHASES = (_t9_arrive, _t4_resolve, _t4prime_swap, _t8_resume, _t5_t6_free_or_again, _t3_negotiate_or_drop,
              _near_pair, _t7_wait, _t2_detect, _t1_start)

    def _negotiate(self, step: int, i: np.ndarray, j: np.ndarray, rho_g: np.ndarray) -> None:
        """T3 for the matched pairs (i[k], j[k]): freeze the priority keys and append the records."""
        if len(i) == 0:
            return
        key = priority_keys(self.settings.priority, rho_g)
        i_wins = (key[i] < key[j]) | ((key[i] == key[j]) & (i < j))
        w = np.where(i_wins, i, j)
        loser = np.where(i_wins, j, i)
        members = np.concatenate((w, loser))
        self.place[members] = _P4
        self.fired[members] = Transition.T3_NEGOTIATE
        self.entered[members] = step
        self.partner[w] = loser
        self.partner[loser] = w
        again = (self.timed_out_with[w] == loser) & (self.timed_out_with[loser] == w)
        self.renegotiated[w] = again
        self.renegotiated[loser] = again
        self.winner[w] = True
        self.winner[loser] = False
        self.records = self.records.append(PairRecords.created_at(step, w, loser, key[w], key[loser]))
        self.counters["negotiated"] += len(w)

    # ------------------------------------------------------------------ invariants
    def waits_for_edges(self) -> np.ndarray:
        """(2, E) intp edges of the waits-for graph: l → w per record, and i → w, i → l per P6 robot."""
        waiting = np.flatnonzero((self.place == _P6) & (self.waits_on >= 0))
        w_of = self.waits_on[waiting]
        l_of = np.where(w_of >= 0, self.partner[w_of], -1)
        src = np.concatenate((self.records.loser, waiting, waiting))
        dst = np.concatenate((self.records.winner, w_of, l_of))
        return np.stack((src, dst))

    def closing_speeds(self, pos: np.ndarray, vel: np.ndarray, avoiding: np.ndarray | None = None) -> np.ndarray:
        """(E,) [m/s] along each waits-for edge src → dst, src's velocity toward dst: v_src · unit(p_dst − p_src),
        at the positions pos (N, 2) [m] the marking was decided at; vel (N, 2) [m/s]. The edges of the robots
        ``avoiding`` (N,) bool are left out: they give way by reciprocal avoidance, not by never closing
        (``docs/crowds.md`` §11)."""
        src, dst = self._never_closing_edges(avoiding)
        d = pos[dst] - pos[src]
        dist = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)
        return (vel[src, 0] * d[:, 0] + vel[src, 1] * d[:, 1]) / dist

    def _never_closing_edges(self, avoiding: np.ndarray | None) -> np.ndarray:
        """(2, E') the waits-for edges whose source gives way by never closing: all of them but those of the
        robots ``avoiding`` (N,) bool (or None: all)."""
        edges = self.waits_for_edges()
        return edges if avoiding is None else edges.compress(~avoiding[edges[0]], axis=1)

    def _pairing_problems(self) -> tuple[list[str], bool]:
        """Invariant 2 (pairing): |P4| = 2|K|, each P4 robot in exactly one record, partner(partner(i)) = i.
        Returns the problems, and True when a record names a robot out of range (nothing more can be checked)."""
        problems: list[str] = []
        n = self.n_robots
        place = self.place
        in_pair = place == _P4
        k = self.n_records
        rw, rl = self.records.winner, self.records.loser
        if np.count_nonzero(in_pair) != 2 * k:
            problems.append(f"pairing: |P4| = {np.count_nonzero(in_pair)} but |K| = {k}")
        members = np.concatenate((rw, rl))
        if members.size and (members.min() < 0 or members.max() >= n):
            problems.append("pairing: record member out of range")
            return problems, True
        times = np.bincount(members, minlength=n)
        if np.any(times[in_pair] != 1) or np.any(times[~in_pair] != 0):
            problems.append(f"pairing: robots in P4 but not in exactly one record: "
                            f"{np.flatnonzero(times != in_pair)[:10]}")
        if k and (np.any(self.partner[rw] != rl) or np.any(self.partner[rl] != rw)
                  or not np.all(self.winner[rw]) or np.any(self.winner[rl])):
            problems.append("pairing: partner/winner arrays disagree with K")
        idx = np.flatnonzero(in_pair)
        p = self.partner[idx]
        if np.any(p < 0) or np.any(self.partner[np.where(p >= 0, p, 0)] != idx):
            problems.append("pairing: partner(partner(i)) != i for a robot in P4")
        if np.any(self.partner[~in_pair] != -1) or np.any(self.winner[~in_pair]):
            problems.append("pairing: robot outside P4 with a partner or the winner flag")
        return problems, False

    def check_invariants(self, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray,
                         check_overlap: bool = True, avoiding: np.ndarray | None = None) -> list[str]:
        """Descriptions of the violated invariants of ``docs/model.md`` §5.5 (empty when all hold).

        pos : (N, 2) float [m] and vel : (N, 2) float [m/s], the state after the robots moved with the
        marking of the last update (vel is the velocity they actually moved with); radius : (N,) float [m];
        avoiding : (N,) bool or None, the robots that gave way by reciprocal avoidance in that step
        (``StepPlan.avoiding``), whose closing speeds are not checked.
        Checks: P-invariant (1), pairing (2), priority at T3 for unswapped records (3), static held robots (4),
        robot–robot overlap (5, only with ``check_overlap``; obstacles are not known here), bounded waiting (6)
        and an acyclic waits-for graph (7).
        """
        place = self.place
        if place.shape != (self.n_robots,) or not np.all((place >= _P1) & (place <= _P6)):
            outside = np.flatnonzero((place < _P1) | (place > _P6))[:10]
            return [f"P-invariant: tokens outside P1..P6 at robots {outside}"]
        problems, fatal = self._pairing_problems()
        if fatal:
            return problems
        problems += self._priority_problems()
        problems += self._static_problems(pos, vel, avoiding)
        if check_overlap:
            problems += _overlap_problems(pos, radius)
        problems += self._bounded_waiting_problems()
        problems += self._waits_for_problems()
        return problems

    def _priority_problems(self) -> list[str]:
        """Invariant 3 (priority): in the unswapped records the frozen keys decide, ties to the lower index."""
        records = self.records
        fresh = records.swaps == 0
        kw, kl = records.key_winner[fresh], records.key_loser[fresh]
        ok = (kw < kl) | ((kw == kl) & (records.winner[fresh] < records.loser[fresh]))
        if np.all(ok):
            return []
        return [f"priority: unswapped records whose winner has the lower priority: {np.flatnonzero(fresh)[~ok][:10]}"]

    def _static_problems(self, pos: np.ndarray, vel: np.ndarray, avoiding: np.ndarray | None) -> list[str]:
        """Invariant 4 (static): what stands still does; with give_way, who gives way never closes on whom it
        waits for, unless it gives way by reciprocal avoidance (``avoiding``)."""
        problems: list[str] = []
        place = self.place
        held = self.standing()
        speed = np.hypot(vel[:, 0], vel[:, 1])
        moving_held = held & ~(speed <= STATIC_SPEED_TOL)
        if moving_held.any():
            problems.append(f"static: held robots moved: {np.flatnonzero(moving_held)[:10]} "
                            f"(places {place[moving_held][:10]}, speeds {speed[moving_held][:10]})")
        if self.settings.give_way:
            closing = self.closing_speeds(pos if self.last_pos is None else self.last_pos, vel, avoiding)
            if np.any(closing > STATIC_SPEED_TOL):
                src = self._never_closing_edges(avoiding)[0]
                problems.append(f"give way: robots moved toward the robot they wait for: "
                                f"{src[closing > STATIC_SPEED_TOL][:10]} (closing {closing[closing > 0][:10]})")
        return problems

    def _bounded_waiting_problems(self) -> list[str]:
        """Invariant 6 (bounded waiting): time in P6 ≤ t_wait + 1 steps, record age ≤ t_neg + 1 steps."""
        if self.last_step is None:
            return []
        problems: list[str] = []
        s = self.settings
        if np.any(self.last_step - self.entered[self.place == _P6] > s.t_wait + 1):
            problems.append("bounded waiting: a robot has been in P6 longer than t_wait + 1 steps")
        if self.n_records and np.any(self.last_step - self.records.created > s.t_neg + 1):
            problems.append("bounded waiting: a record is older than t_neg + 1 steps")
        return problems

    def _waits_for_problems(self) -> list[str]:
        """Invariant 7 (waits-for): P6 robots wait on a present record, nobody waits on a P6 robot, and no cycle."""
        n = self.n_robots
        place = self.place
        waiting = place == _P6
        wo = self.waits_on
        problems: list[str] = []
        if np.any(wo[~waiting] != -1):
            problems.append("waits-for: waits_on set for a robot outside P6")
        target = wo[waiting]
        if np.any(target < 0) or np.any(target >= n):
            problems.append("waits-for: a P6 robot waits on no record")
        elif target.size and not np.all((place[target] == _P4) & self.winner[target]):
            problems.append("waits-for: a P6 robot waits on a record that is not in K")
        else:
            edges = self.waits_for_edges()
            if edges.size and np.any(place[edges[1]] == _P6):
                problems.append("waits-for: an edge points at a P6 robot")
            if _has_cycle(n, edges):
                problems.append("waits-for: the graph has a cycle")
        return problems


def _overlap_problems(pos: np.ndarray, radius: np.ndarray) -> list[str]:
    """Invariant 5 (safety between robots): no two robots overlap by more than OVERLAP_TOL."""
    if len(pos) < 2:
        return []
    from scipy.spatial import cKDTree

    tree = cKDTree(pos)
    close = tree.query_pairs(2.0 * float(radius.max()), output_type="ndarray")
    if len(close):
        i, j = close[:, 0], close[:, 1]
        gap = np.hypot(*(pos[i] - pos[j]).T) - (radius[i] + radius[j])
        bad = gap < -OVERLAP_TOL
        if bad.any():
            return [f"safety: overlapping robots {close[bad][:10].tolist()}"]
    return []


def _has_cycle(n: int, edges: np.ndarray) -> bool:
    """True when the directed graph (2, E) on n nodes has a cycle: peel off sinks round by round (Kahn)."""
    src, dst = edges
    alive = np.ones(len(src), dtype=bool)
    while alive.any():
        out_degree = np.bincount(src[alive], minlength=n)
        sink = out_degree == 0
        # An edge into a sink can never be on a cycle; dropping it may create new sinks.
        drop = alive & sink[dst]
        if not drop.any():
            return True
        alive &= ~drop
    return False
