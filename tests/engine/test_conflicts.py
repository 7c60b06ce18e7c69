"""Tests of the Petri-net conflict resolver: predicates, single transitions, priority, matching, invariants."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from robpath.engine.conflicts import (
    ConflictNet,
    ConflictSettings,
    PairRecords,
    Place,
    Transition,
    closest_approach,
    greedy_matching,
    pair_geometry,
)
from robpath.errors import ScenarioError
from robpath.model.params import ConflictParams

try:  # tests/engine may become a package; both layouts import the harness
    from .conflict_harness import KinematicHarness, jittered_grid
except ImportError:
    from conflict_harness import KinematicHarness, jittered_grid

P1, P2, P3, P4, P5, P6 = (int(p) for p in Place)

# Hypothesis' "explain" phase imports libcst, whose DeprecationWarning (an error here) would hide a real failure.
PHASES = (Phase.explicit, Phase.reuse, Phase.generate, Phase.target, Phase.shrink)


# --------------------------------------------------------------------------- helpers
def all_pairs(n: int) -> np.ndarray:
    """(2, n(n−1)/2) every pair i < j; the tests hand the net every pair, the harness uses a KD-tree."""
    return np.array(np.triu_indices(n, 1))


class Bench:
    """A hand-driven net: the test sets positions and velocities, then calls tick()."""

    def __init__(self, pos, vel=None, radius=0.25, rho_g=None, **overrides):
        self.pos = np.array(pos, dtype=float)
        n = len(self.pos)
        self.vel = np.zeros((n, 2)) if vel is None else np.array(vel, dtype=float)
        self.radius = np.full(n, radius, dtype=float)
        self.rho_g = np.arange(10.0, 10.0 + n) if rho_g is None else np.array(rho_g, dtype=float)
        self.arrived = np.zeros(n, dtype=bool)
        self.stuck = np.zeros(n, dtype=np.int64)
        self.net = ConflictNet(n, ConflictSettings(**overrides))
        self.step = 0

    def tick(self, times: int = 1) -> np.ndarray:
        """Run ``times`` updates on the current state; returns the marking after the last one."""
        for _ in range(times):
            self.net.update(self.step, self.pos, self.vel, self.radius, self.rho_g, self.arrived, self.stuck,
                            all_pairs(len(self.pos)))
            self.step += 1
        return self.net.place.copy()

    def started(self) -> "Bench":
        self.net.start()
        self.tick()
        return self


def head_on_bench(**overrides) -> Bench:
    """Robots 0 and 1, 1.2 m apart on the x axis, driving at each other at 1 m/s (d_min = 0 < d_safe)."""
    b = Bench([[0.0, 0.0], [1.2, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], **overrides)
    return b.started()


def negotiated_bench(**overrides) -> Bench:
    """The head-on pair after T2 and T3: robot 0 (smaller rho_g) wins, robot 1 is the static loser."""
    b = head_on_bench(**overrides)
    b.tick(2)
    assert list(b.net.place) == [P4, P4]
    b.vel[1] = 0.0  # the loser holds
    return b


# --------------------------------------------------------------------------- predicates
def test_closest_approach_head_on():
    # Δp = (4, 0), Δv = (−2, 0): t* = 8/4 = 2 s, d_min = |(4, 0) + 2(−2, 0)| = 0.
    d, t = closest_approach(np.array([[4.0, 0.0]]), np.array([[-2.0, 0.0]]), horizon=2.0)
    assert t[0] == pytest.approx(2.0) and d[0] == pytest.approx(0.0, abs=1e-12)
    # A 1 s horizon stops short: t* = 1 s, d_min = 4 − 2 = 2 m.
    d, t = closest_approach(np.array([[4.0, 0.0]]), np.array([[-2.0, 0.0]]), horizon=1.0)
    assert t[0] == pytest.approx(1.0) and d[0] == pytest.approx(2.0)


def test_closest_approach_crossing():
    # i at (−2, 0) with v (1, 0); j at (0, −2) with v (0, 1):
    # Δp = (2, −2), Δv = (−1, 1), Δp·Δv = −4, |Δv|² = 2, so t* = 2 s and the robots meet.
    d, t = closest_approach(np.array([[2.0, -2.0]]), np.array([[-1.0, 1.0]]), horizon=3.0)
    assert t[0] == pytest.approx(2.0) and d[0] == pytest.approx(0.0, abs=1e-12)
    # j one metre later, at (0, −3): Δp·Δv = −5, t* = 2.5 s, offset (−0.5, −0.5), d_min = √0.5.
    d, t = closest_approach(np.array([[2.0, -3.0]]), np.array([[-1.0, 1.0]]), horizon=3.0)
    assert t[0] == pytest.approx(2.5) and d[0] == pytest.approx(np.sqrt(0.5))
    # With T_h = 2 s the approach is cut at t = 2: offset (0, −1), d_min = 1.
    d, t = closest_approach(np.array([[2.0, -3.0]]), np.array([[-1.0, 1.0]]), horizon=2.0)
    assert t[0] == pytest.approx(2.0) and d[0] == pytest.approx(1.0)


def test_closest_approach_parallel_and_separating():
    # Same velocity: no relative motion, t* = 0 and d_min is today's distance 5.
    d, t = closest_approach(np.array([[3.0, 4.0]]), np.array([[0.0, 0.0]]), horizon=2.0)
    assert t[0] == 0.0 and d[0] == pytest.approx(5.0)
    # Separating (Δp·Δv = 2 > 0): −Δp·Δv/|Δv|² = −2 is clamped to 0, so d_min = |Δp| = 2.
    d, t = closest_approach(np.array([[2.0, 0.0]]), np.array([[1.0, 0.0]]), horizon=2.0)
    assert t[0] == 0.0 and d[0] == pytest.approx(2.0)
    # Passing beside at a 1 m offset: Δp = (3, 1), Δv = (−1, 0) -> t* = 3 clamped to T = 5 stays 3, d_min = 1.
    d, t = closest_approach(np.array([[3.0, 1.0]]), np.array([[-1.0, 0.0]]), horizon=5.0)
    assert t[0] == pytest.approx(3.0) and d[0] == pytest.approx(1.0)


def test_pair_geometry_radii_margin_and_reach():
    pos = np.array([[0.0, 0.0], [3.0, 0.0]])
    vel = np.zeros((2, 2))
    radius = np.array([0.2, 0.5])
    i, j = np.array([0]), np.array([1])
    g = pair_geometry(pos, vel, radius, i, j, ConflictSettings(rho0=1.0))
    # margin None -> the larger radius 0.5: d_safe = 0.2 + 0.5 + 0.5 = 1.2; R_c = 1 + 0.7; h = 0.5 · 0.5.
    assert g.d_safe[0] == pytest.approx(1.2)
    assert g.r_c[0] == pytest.approx(1.7)
    assert g.hysteresis[0] == pytest.approx(0.25)
    g = pair_geometry(pos, vel, radius, i, j, ConflictSettings(rho0=2.0, margin=0.1))
    assert g.d_safe[0] == pytest.approx(0.8) and g.r_c[0] == pytest.approx(2.7)


def test_conflict_needs_reach_and_predicted_closeness():
    s = ConflictSettings()  # r = 0.25: d_safe = 0.75, R_c = 1.5, h = 0.125
    r = np.full(2, 0.25)
    i, j = np.array([0]), np.array([1])
    head_on = pair_geometry(np.array([[0, 0], [1.4, 0]]), np.array([[1, 0], [-1, 0]]), r, i, j, s)
    assert head_on.conflict()[0] and not head_on.clear()[0]
    too_far = pair_geometry(np.array([[0, 0], [1.6, 0]]), np.array([[1, 0], [-1, 0]]), r, i, j, s)
    assert not too_far.conflict()[0] and too_far.clear()[0]
    # Passing 0.8 m apart (≥ d_safe = 0.75): no conflict.
    passing = pair_geometry(np.array([[0, 0], [1.0, 0.8]]), np.array([[1, 0], [-1, 0]]), r, i, j, s)
    assert not passing.conflict()[0]


def test_clear_has_hysteresis_and_a_separating_exit():
    s = ConflictSettings()  # d_safe = 0.75, d_safe + h = 0.875
    r = np.full(2, 0.25)
    i, j = np.array([0]), np.array([1])
    static = np.zeros((2, 2))
    inside_band = pair_geometry(np.array([[0, 0], [0.8, 0]]), static, r, i, j, s)
    assert not inside_band.conflict()[0] and not inside_band.clear()[0]  # neither: the hysteresis band
    beyond_band = pair_geometry(np.array([[0, 0], [0.9, 0]]), static, r, i, j, s)
    assert beyond_band.clear()[0]
    # The same 0.8 m, now moving apart: separating with |Δp| ≥ d_safe is clear at once.
    apart = pair_geometry(np.array([[0, 0], [0.8, 0]]), np.array([[0, 0], [1, 0]]), r, i, j, s)
    assert apart.clear()[0]
    # Separating but still closer than d_safe: not clear.
    touching = pair_geometry(np.array([[0, 0], [0.6, 0]]), np.array([[0, 0], [1, 0]]), r, i, j, s)
    assert not touching.clear()[0]


def test_predicates_are_exactly_symmetric():
    rng = np.random.default_rng(3)
    pos, vel, r = rng.normal(size=(20, 2)), rng.normal(size=(20, 2)), rng.uniform(0.1, 0.4, 20)
    i, j = np.array(np.triu_indices(20, 1))
    s = ConflictSettings()
    forward, backward = pair_geometry(pos, vel, r, i, j, s), pair_geometry(pos, vel, r, j, i, s)
    for f, b in zip(forward, backward):
        np.testing.assert_array_equal(f, b)


# --------------------------------------------------------------------------- settings
def test_settings_from_params():
    s = ConflictSettings.from_params(ConflictParams(priority="lower-id", horizon=3.0, margin=0.1), 1.5)
    assert (s.priority, s.horizon, s.margin, s.rho0) == ("lower-id", 3.0, 0.1, 1.5)
    assert ConflictSettings.from_params(ConflictParams(), 1.0).margin is None


def test_settings_refuse_bad_values_with_the_choices():
    with pytest.raises(ScenarioError, match="closer-to-target, lower-id, farther-from-target"):
        ConflictSettings(priority="random")
    with pytest.raises(ScenarioError, match="horizon"):
        ConflictSettings(horizon=0.0)
    with pytest.raises(ScenarioError, match="t_neg"):
        ConflictSettings(t_neg=0)


# --------------------------------------------------------------------------- single transitions
def test_all_tokens_start_in_p1_and_hold():
    b = Bench([[0, 0], [5, 0]])
    assert list(b.net.place) == [P1, P1] and b.net.hold().all()
    b.tick(3)  # no start signal: nothing fires
    assert list(b.net.place) == [P1, P1] and np.all(b.net.fired == -1)


def test_t1_start_skips_arrived_robots():
    b = Bench([[0, 0], [5, 0]])
    b.arrived[1] = True
    b.net.start()
    assert list(b.tick()) == [P2, P1]
    assert b.net.fired[0] == Transition.T1_START and b.net.counters["starts"] == 1
    assert list(b.net.hold()) == [False, True]


def test_t9_arrive_parks_and_t1_restarts_a_robot_whose_target_moved():
    b = Bench([[0, 0], [5, 0]]).started()
    b.arrived[0] = True
    assert list(b.tick()) == [P1, P2]
    assert b.net.fired[0] == Transition.T9_ARRIVE
    b.arrived[0] = False  # the target moved away
    assert list(b.tick()) == [P2, P2]


def test_t2_detect_and_free_partners_only():
    b = head_on_bench()
    assert list(b.net.place) == [P2, P2]  # T1 fired this step, so T2 waits for the next one
    assert list(b.tick()) == [P3, P3]
    assert b.net.counters["detected"] == 2 and np.all(b.net.fired == Transition.T2_DETECT)
    # A robot driving at a parked robot (P1 is not free) detects nothing.
    c = Bench([[0, 0], [1.2, 0]], [[1, 0], [0, 0]]).started()
    c.arrived[1] = True
    c.tick()
    assert list(c.tick()) == [P2, P1] and c.net.counters["detected"] == 0


def test_t3_negotiate_makes_a_record_and_holds_the_loser():
    b = head_on_bench()
    b.tick()  # T2
    assert list(b.tick()) == [P4, P4]  # T3
    net = b.net
    assert net.counters["negotiated"] == 1 and net.n_records == 1
    assert (net.rec_winner[0], net.rec_loser[0], net.rec_created[0], net.rec_swaps[0]) == (0, 1, 2, 0)
    assert list(net.partner) == [1, 0] and list(net.winner) == [True, False]
    assert list(net.hold()) == [False, True]
    assert np.all(net.fired == Transition.T3_NEGOTIATE)


def test_t3_drop_when_the_conflict_vanishes():
    b = head_on_bench()
    b.tick()  # both in P3
    b.vel[:] = 0.0  # both stopped 1.2 m apart: d_min = 1.2 ≥ d_safe
    assert list(b.tick()) == [P2, P2]
    assert b.net.counters["dropped"] == 2 and b.net.counters["negotiated"] == 0


def test_t4_resolve_when_clear_then_dwell_then_t5():
    b = negotiated_bench(min_dwell=3)
    b.pos[0] = [0.2, 1.0]  # the winner went round: 1.02 m from the static loser, beyond d_safe + h
    b.vel[0] = [1.0, 0.0]
    assert list(b.tick()) == [P5, P5]
    net = b.net
    assert net.counters["resolved"] == 1 and net.counters["timeouts"] == 0 and net.n_records == 0
    assert list(net.partner) == [-1, -1] and not net.winner.any()
    b.pos[0] = [5.0, 5.0]  # far away: no conflict any more
    created = b.step - 1
    assert list(b.tick(2)) == [P5, P5]  # dwell: 2 steps after entering is not yet 3
    assert b.step - 1 - created == 2
    assert list(b.tick()) == [P2, P2]
    assert net.counters["freed"] == 2 and np.all(net.fired == Transition.T5_FREE)


def test_t4_keeps_the_pair_inside_the_hysteresis_band():
    b = negotiated_bench()
    b.pos[0] = [0.4, 0.0]  # 0.8 m from the loser: no conflict (≥ 0.75) but not clear (< 0.875)
    b.vel[0] = 0.0
    assert list(b.tick(5)) == [P4, P4]


def test_a_token_fires_once_per_step_t4_then_not_t5():
    b = negotiated_bench(min_dwell=0)
    b.pos[0] = [5.0, 5.0]
    assert list(b.tick()) == [P5, P5]  # T5 would be enabled, but these tokens fired T4 already
    assert list(b.tick()) == [P2, P2]


def test_t6_again_when_a_new_conflict_waits_after_the_dwell():
    b = negotiated_bench(min_dwell=1)
    b.pos[0] = [1.2, 1.0]  # 1 m above the loser: clear
    b.vel[0] = [0.0, 0.0]
    assert list(b.tick()) == [P5, P5]
    b.pos[0] = [1.2, 0.9]
    b.vel[0] = [0.0, -1.0]  # driving down onto the loser again
    assert list(b.tick()) == [P3, P3]
    assert b.net.counters["again"] == 2 and np.all(b.net.fired == Transition.T6_AGAIN)
    assert list(b.tick()) == [P4, P4] and b.net.counters["negotiated"] == 2


def test_t4_timeout_after_t_neg_steps():
    b = negotiated_bench(t_neg=10, progress_window=1000)
    created = int(b.net.rec_created[0])
    for _ in range(9):  # ages 1..9 (≤ t_neg): the pair stays
        b.tick()
    assert b.net.n_records == 1
    b.tick()  # age 10 = t_neg: still not older than t_neg
    assert b.net.n_records == 1 and b.step - 1 - created == 10
    assert list(b.tick()) == [P5, P5]  # age 11 > t_neg
    assert b.net.counters["timeouts"] == 1 and b.net.counters["resolved"] == 1
    assert list(b.net.timed_out) == [False, True]  # the loser, which may back off


def test_t4_swap_after_w_steps_without_progress_then_timeout():
    b = negotiated_bench(progress_window=5, max_swaps=2, t_neg=40)
    net = b.net
    b.pos[0] = [0.7, 0.0]  # in contact with the loser (0.5 m = 2r), standing: never clear
    b.vel[:] = 0.0
    swaps_at = []
    for _ in range(45):
        w_before = net.rec_winner.copy()
        b.stuck[:] += 1  # nobody makes progress: the winner is blocked by the static loser
        b.tick()
        if net.n_records and w_before.size and net.rec_winner[0] != w_before[0]:
            swaps_at.append(b.step - 1)
            assert list(net.hold()) == [net.rec_winner[0] == 1, net.rec_winner[0] == 0]
        assert net.check_invariants(b.pos, np.where(net.hold()[:, None], 0.0, b.vel), b.radius) == []
    created = 2
    # The first swap comes W = 5 steps after T3; the second W steps after the first; then no more (S_max = 2).
    assert swaps_at == [created + 5, created + 10]
    assert net.counters["swaps"] == 2
    assert net.counters["timeouts"] == 1  # age > 40 at step 43


def test_swap_waits_for_the_new_winner_to_have_its_own_w_steps():
    # stuck_steps of the old loser is already large (it stood still); it must not swap back at once.
    b = negotiated_bench(progress_window=5, max_swaps=5, t_neg=1000)
    b.pos[0] = [0.7, 0.0]
    b.vel[:] = 0.0
    b.stuck[:] = 100
    b.tick()  # age 1: too young for a swap even though stuck_steps ≥ W
    assert b.net.counters["swaps"] == 0
    b.tick(4)  # age 5: the first swap
    assert b.net.counters["swaps"] == 1
    b.tick(4)
    assert b.net.counters["swaps"] == 1
    b.tick()
    assert b.net.counters["swaps"] == 2


def three_robot_bench(**overrides) -> Bench:
    """Robots 0 and 1 head-on; robot 2 comes down onto their meeting point."""
    b = Bench([[0.0, 0.0], [1.2, 0.0], [0.6, 1.1]], [[1.0, 0.0], [-1.0, 0.0], [0.0, -1.0]],
              rho_g=[5.0, 6.0, 7.0], **overrides)
    return b.started()


def test_t7_third_robot_waits_in_task6():
    b = three_robot_bench()
    assert list(b.tick()) == [P3, P3, P3]  # all three conflict pairwise
    # Matching: (0, 1) has d_min = 0; (0, 2) and (1, 2) meet later or miss by more. (0, 1) is taken,
    # robot 2 conflicts with a pair member, so T7 sends it to P6 in the same step.
    g = pair_geometry(b.pos, b.vel, b.radius, np.array([0, 0, 1]), np.array([1, 2, 2]), b.net.settings)
    assert np.all(g.conflict()) and np.argmin(g.d_min) == 0
    assert list(b.tick()) == [P4, P4, P6]
    net = b.net
    assert net.counters["waits"] == 1 and net.waits_on[2] == 0 and list(net.hold()) == [False, True, True]
    assert net.fired[2] == Transition.T7_WAIT


def test_t7_from_task2_replaces_t2_near_a_pair():
    # The head-on pair negotiates while robot 2 is far away and moving in P2.
    b = Bench([[0.0, 0.0], [1.2, 0.0], [20.0, 20.0]], [[1.0, 0.0], [-1.0, 0.0], [0.0, -1.0]]).started()
    assert list(b.tick(2)) == [P4, P4, P2]
    b.vel[1] = 0.0
    # Robot 2 arrives above the static loser, driving down at it: conflict with a pair member, so
    # near_pair holds and it goes to P6 (T7) instead of P3 (T2).
    b.pos[2] = [1.2, 1.2]
    assert list(b.tick()) == [P4, P4, P6]
    assert b.net.counters["detected"] == 2 and b.net.waits_on[2] == 0
    assert b.net.fired[2] == Transition.T7_WAIT


def test_t8_resume_when_the_record_goes():
    b = three_robot_bench()
    b.tick(2)
    assert list(b.net.place) == [P4, P4, P6]
    b.vel[1:] = 0.0
    b.pos[0] = [0.6, -1.0]  # the winner went round below: 1.17 m from robot 1, clear
    b.vel[0] = [1.0, 0.0]
    assert list(b.tick()) == [P5, P5, P2]  # T4, then T8 in the same step
    assert b.net.fired[2] == Transition.T8_RESUME and b.net.counters["resumed"] == 1
    assert b.net.waits_on[2] == -1


def test_t8_resume_after_t_wait_even_if_the_record_stays():
    b = three_robot_bench(t_wait=5, t_neg=1000, progress_window=1000)
    b.tick(2)
    entered = b.step - 1
    b.vel[1:] = 0.0
    b.tick(5)
    assert b.net.place[2] == P6
    b.tick()
    assert b.step - 1 - entered == 6 and b.net.place[2] == P2
    assert b.net.counters["wait_timeouts"] == 1 and b.net.n_records == 1


def test_waits_on_follows_a_swap():
    b = three_robot_bench(progress_window=3, t_wait=1000, t_neg=1000)
    b.tick(2)
    b.pos[0] = [0.7, 0.0]  # the winner stands against the loser: not clear
    b.vel[:] = 0.0
    b.stuck[:] = 100
    b.tick(3)
    assert b.net.counters["swaps"] == 1 and b.net.rec_winner[0] == 1
    assert b.net.waits_on[2] == 1 and b.net.place[2] == P6  # still waiting on the same record
    assert b.net.check_invariants(b.pos, b.vel, b.radius) == []


# --------------------------------------------------------------------------- priority
@pytest.mark.parametrize("rule, rho_g, expected_winner", [
    ("closer-to-target", [8.0, 3.0], 1),
    ("closer-to-target", [3.0, 8.0], 0),
    ("closer-to-target", [4.0, 4.0], 0),  # tie -> lower id
    ("lower-id", [8.0, 3.0], 0),
    ("farther-from-target", [8.0, 3.0], 0),
    ("farther-from-target", [3.0, 8.0], 1),
    ("farther-from-target", [4.0, 4.0], 0),
])
def test_priority_rules(rule, rho_g, expected_winner):
    b = Bench([[0.0, 0.0], [1.2, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], rho_g=rho_g, priority=rule).started()
    b.tick(2)
    assert b.net.rec_winner[0] == expected_winner and b.net.winner[expected_winner]


def test_priority_is_frozen_at_t3():
    b = negotiated_bench()  # rho_g = (10, 11): robot 0 won
    b.rho_g[:] = [50.0, 1.0]  # robot 1 is now far closer to its target
    b.tick(10)
    assert b.net.rec_winner[0] == 0 and list(b.net.hold()) == [False, True]
    assert b.net.check_invariants(b.pos, b.vel, b.radius) == []


# --------------------------------------------------------------------------- matching
def sequential_greedy(n, i, j, d_min, t_star):
    """The plain reference: sort, walk, accept a pair when both robots are unmatched."""
    keys = sorted(range(len(i)), key=lambda k: (d_min[k], t_star[k], min(i[k], j[k]), max(i[k], j[k]), k))
    matched = [False] * n
    out = []
    for k in keys:
        if not matched[i[k]] and not matched[j[k]]:
            matched[i[k]] = matched[j[k]] = True
            out.append(k)
    return out


def test_matching_takes_several_rounds_on_a_chain():
    # Path 0-1-2-3-4 with ranks rising along it: only (0,1) is dominant first; then (2,3).
    i, j = np.array([0, 1, 2, 3]), np.array([1, 2, 3, 4])
    d = np.array([0.1, 0.2, 0.3, 0.4])
    assert greedy_matching(5, i, j, d, np.zeros(4)).tolist() == [0, 2]
    # Reversed ranks: (3,4) first, then (1,2); robot 0 stays unmatched.
    assert greedy_matching(5, i, j, d[::-1].copy(), np.zeros(4)).tolist() == [3, 1]


def test_matching_ties_go_to_t_star_then_ids():
    i, j = np.array([2, 0, 0]), np.array([3, 1, 2])
    d = np.zeros(3)
    assert greedy_matching(4, i, j, d, np.array([1.0, 1.0, 0.5])).tolist() == [2]  # smallest t* wins
    assert greedy_matching(4, i, j, d, np.ones(3)).tolist() == [1, 0]  # then (min id, max id)


@settings(max_examples=200, deadline=None, phases=PHASES)
@given(n=st.integers(2, 12), data=st.data())
def test_matching_equals_the_sequential_greedy(n, data):
    possible = [(a, b) for a in range(n) for b in range(a + 1, n)]
    chosen = data.draw(st.lists(st.sampled_from(possible), unique=True, max_size=len(possible)))
    flip = data.draw(st.lists(st.booleans(), min_size=len(chosen), max_size=len(chosen)))
    i = np.array([b if f else a for (a, b), f in zip(chosen, flip)], dtype=np.intp)
    j = np.array([a if f else b for (a, b), f in zip(chosen, flip)], dtype=np.intp)
    # Few distinct values so that ties on d_min and t* are common and the id keys decide.
    d = np.array(data.draw(st.lists(st.sampled_from([0.0, 0.5, 1.0]), min_size=len(i), max_size=len(i))))
    t = np.array(data.draw(st.lists(st.sampled_from([0.0, 2.0]), min_size=len(i), max_size=len(i))))
    got = greedy_matching(n, i, j, d, t).tolist()
    assert got == sequential_greedy(n, i.tolist(), j.tolist(), d.tolist(), t.tolist())


# --------------------------------------------------------------------------- the invariant checker can fail
def test_check_invariants_reports_violations():
    b = three_robot_bench()
    b.tick(2)
    net = b.net
    b.vel[1:] = 0.0
    assert net.check_invariants(b.pos, b.vel, b.radius) == []
    src, dst = net.waits_for_edges()
    assert 1 in src.tolist(), "robot 1 should wait for someone"
    toward = b.pos[dst[src.tolist().index(1)]] - b.pos[1]
    toward /= np.hypot(*toward)
    moving = b.vel.copy()
    moving[1] = 0.1 * toward            # giving way: moving toward whom it waits for is the violation
    assert any(p.startswith("give way") for p in net.check_invariants(b.pos, moving, b.radius))
    moving[1] = -0.1 * toward
    assert net.check_invariants(b.pos, moving, b.radius) == []
    net.settings = replace(net.settings, give_way=False)    # the paper: any motion of a held robot
    assert any(p.startswith("static") for p in net.check_invariants(b.pos, moving, b.radius))
    net.settings = replace(net.settings, give_way=True)
    overlapping = b.pos.copy()
    overlapping[2] = overlapping[1] + [0.1, 0.0]
    assert any(p.startswith("safety") for p in net.check_invariants(overlapping, b.vel, b.radius))
    net.place[0] = P2
    assert any(p.startswith("pairing") for p in net.check_invariants(b.pos, b.vel, b.radius))
    net.place[0] = P4
    net.rec_key_winner[0] = 99.0
    assert any(p.startswith("priority") for p in net.check_invariants(b.pos, b.vel, b.radius))
    net.rec_key_winner[0] = 5.0
    net.last_step += 500
    assert any(p.startswith("bounded") for p in net.check_invariants(b.pos, b.vel, b.radius))
    net.last_step -= 500
    net.place[2] = P2  # a waits_on left behind
    assert any(p.startswith("waits-for") for p in net.check_invariants(b.pos, b.vel, b.radius))
    net.place[2] = P6
    assert net.check_invariants(b.pos, b.vel, b.radius) == []


def test_cycle_detection_on_a_corrupted_pairing():
    # Robot 0 waits on the record (1, 2) while being that record's winner's awaited party: fabricate
    # l → w and w → l edges by listing the same pair twice, reversed.
    b = negotiated_bench()
    net = b.net
    net.records = net.records.keep(np.array([0, 0]))  # the record twice ...
    net.rec_winner = np.array([0, 1])  # ... the second one reversed: edges 1 → 0 and 0 → 1
    net.rec_loser = np.array([1, 0])
    problems = net.check_invariants(b.pos, b.vel, b.radius)
    assert any("cycle" in p for p in problems)


# --------------------------------------------------------------------------- reset
def test_reset_clears_everything():
    b = three_robot_bench()
    b.tick(2)
    b.net.reset()
    assert np.all(b.net.place == P1) and b.net.n_records == 0 and not b.net.started
    assert all(v == 0 for v in b.net.counters.values()) and np.all(b.net.waits_on == -1)


# --------------------------------------------------------------------------- the records K and the phase table
def hand_made_records() -> PairRecords:
    """Three records with a different value in every cell, so that a row or column mixed up shows."""
    return PairRecords(winner=np.array([0, 2, 4], dtype=np.intp), loser=np.array([1, 3, 5], dtype=np.intp),
                       created=np.array([10, 11, 12], dtype=np.int64), swaps=np.array([0, 1, 2], dtype=np.int64),
                       since=np.array([20, 21, 22], dtype=np.int64), key_winner=np.array([0.5, 1.5, 2.5]),
                       key_loser=np.array([3.5, 4.5, 5.5]))


def rows(records: PairRecords) -> list[tuple]:
    return list(zip(*(column.tolist() for column in records.columns())))


def test_pair_records_keep_append_and_swap_whole_rows():
    k = hand_made_records()
    assert len(k) == 3 and len(PairRecords.empty()) == 0
    assert rows(k.keep(np.array([True, False, True]))) == [(0, 1, 10, 0, 20, 0.5, 3.5), (4, 5, 12, 2, 22, 2.5, 5.5)]
    assert rows(k.keep(np.array([2, 2]))) == [(4, 5, 12, 2, 22, 2.5, 5.5)] * 2      # index arrays too
    new = PairRecords.created_at(30, np.array([6], dtype=np.intp), np.array([7], dtype=np.intp), np.array([0.1]),
                                 np.array([0.2]))
    assert rows(new) == [(6, 7, 30, 0, 30, 0.1, 0.2)]                                # no swaps, since = created
    both = k.append(new)
    assert rows(both) == rows(k) + rows(new)
    assert [c.dtype for c in both.columns()] == [c.dtype for c in k.columns()]
    assert [c.dtype for c in PairRecords.empty().append(new).columns()] == [c.dtype for c in k.columns()]
    assert rows(k.append(PairRecords.empty())) == rows(k) and len(k.keep(np.zeros(3, bool))) == 0
    swapped = k.swapped(np.array([False, True, False]), 40)
    assert rows(swapped) == [(0, 1, 10, 0, 20, 0.5, 3.5), (3, 2, 11, 2, 40, 4.5, 1.5), (4, 5, 12, 2, 22, 2.5, 5.5)]
    assert rows(k) == rows(hand_made_records())                                      # a value: k is unchanged


def test_the_nets_rec_columns_read_and_replace_its_records():
    net = negotiated_bench().net
    assert net.rec_winner is net.records.winner and net.rec_key_loser is net.records.key_loser
    net.rec_loser = np.array([2])
    assert net.records.loser.tolist() == [2] and net.rec_loser.tolist() == [2]


def test_the_phase_table_fires_the_transitions_in_the_documented_order():
    # Each phase's docstring opens with the transitions it fires ("T5 free / T6 again: ...").
    heads = [phase.__doc__.split(":")[0] for phase in ConflictNet.PHASES]
    fired = ["/".join(re.findall(r"T\d'?", head)) for head in heads]
    assert heads[fired.index("T7") - 1].startswith("near_pair")       # evaluated after T3, read by T7 and T2
    documented = re.search(r"Phase order: ([^;]*);", (Path(__file__).resolve().parents[2] / "docs" / "model.md")
                           .read_text(encoding="utf-8")).group(1)
    assert [f for f in fired if f] == documented.split(", ") == ["T9", "T4", "T4'", "T8", "T5/T6", "T3/T3'", "T7",
                                                                 "T2", "T1"]


# --------------------------------------------------------------------------- random inputs
def random_step_state(rng, n, hold):
    """Positions in a 2 m box, random velocities (zero for held robots), distinct distances to target."""
    pos = rng.uniform(0, 2, (n, 2))
    vel = rng.uniform(-1, 1, (n, 2)) * ~hold[:, None]
    rho_g = rng.permutation(n) + rng.uniform(0.1, 0.9, n)
    arrived = rng.random(n) < 0.05
    stuck = rng.integers(0, 6, n)
    return pos, vel, 0.2 * np.ones(n), rho_g, arrived, stuck


FAST = dict(t_neg=6, t_wait=4, progress_window=2, max_swaps=2, min_dwell=1)


@settings(max_examples=40, deadline=None, phases=PHASES)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 14))
def test_invariants_hold_on_arbitrary_inputs(seed, n):
    rng = np.random.default_rng(seed)
    net = ConflictNet(n, ConflictSettings(**FAST))
    net.start()
    for step in range(20):
        pos, vel, r, rho_g, arrived, stuck = random_step_state(rng, n, net.hold())
        net.update(step, pos, vel, r, rho_g, arrived, stuck, all_pairs(n))
        assert net.check_invariants(pos, vel * ~net.hold()[:, None], r, check_overlap=False) == []


@settings(max_examples=40, deadline=None, phases=PHASES)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 14))
def test_permuting_robots_permutes_the_marking(seed, n):
    rng = np.random.default_rng(seed)
    perm = rng.permutation(n)  # new robot k is old robot perm[k]
    inv = np.argsort(perm)
    cfg = ConflictSettings(priority="closer-to-target", **FAST)
    net, net_p = ConflictNet(n, cfg), ConflictNet(n, cfg)
    net.start()
    net_p.start()

    def relabel(index):
        return np.where(index >= 0, inv[np.maximum(index, 0)], -1)

    for step in range(20):
        pos, vel, r, rho_g, arrived, stuck = random_step_state(rng, n, net.hold())
        pairs = all_pairs(n)
        pairs_p = relabel(pairs)
        pairs_p = pairs_p[:, rng.permutation(pairs_p.shape[1])]  # any pair order and orientation
        net.update(step, pos, vel, r, rho_g, arrived, stuck, pairs)
        net_p.update(step, pos[perm], vel[perm], r[perm], rho_g[perm], arrived[perm], stuck[perm], pairs_p)
        np.testing.assert_array_equal(net_p.place, net.place[perm])
        np.testing.assert_array_equal(net_p.winner, net.winner[perm])
        np.testing.assert_array_equal(net_p.partner, relabel(net.partner[perm]))
        np.testing.assert_array_equal(net_p.waits_on, relabel(net.waits_on[perm]))
        assert net_p.counters == net.counters


# --------------------------------------------------------------------------- kinematic scenarios
def loser_speeds_in_p4(history):
    """Speeds of every robot that was a P4 loser in a recorded step."""
    out = []
    for h in history:
        losers = (h["place"] == P4) & ~h["winner"]
        out.extend(h["speed"][losers].tolist())
    return np.array(out)


def test_scenario_head_on_swap():
    sim = KinematicHarness([[-5.0, 0.0], [5.0, 0.0]], [[5.0, 0.0], [-5.0, 0.0]])
    assert sim.run(600, record=True, until_arrived=True) == []
    t3_steps = [h["step"] for h in sim.history if np.any(h["fired"] == Transition.T3_NEGOTIATE)]
    assert len(t3_steps) == 1 and sim.net.counters["negotiated"] == 1
    speeds = loser_speeds_in_p4(sim.history)
    assert speeds.size > 0 and np.all(speeds == 0.0)
    assert np.all(sim.rho_g() <= 1e-3) and np.all(sim.net.place == P1)
    assert sim.net.counters["timeouts"] == 0 and sim.net.counters["swaps"] == 0


def test_scenario_crossing_at_90_degrees():
    sim = KinematicHarness([[-5.0, 0.0], [0.0, -5.0]], [[5.0, 0.0], [0.0, 5.0]])
    assert sim.run(800, record=True, until_arrived=True) == []
    assert sim.net.counters["negotiated"] >= 1
    speeds = loser_speeds_in_p4(sim.history)
    assert speeds.size > 0 and np.all(speeds == 0.0)
    assert np.all(sim.rho_g() <= 1e-3) and sim.net.counters["timeouts"] == 0


def test_scenario_three_robots_at_120_degrees():
    angles = np.deg2rad([90.0, 210.0, 330.0])
    start = 5.0 * np.stack((np.cos(angles), np.sin(angles)), axis=1)
    sim = KinematicHarness(start, -start)
    assert sim.run(1000, record=True, until_arrived=True) == []
    first = next(h for h in sim.history if np.any(h["fired"] == Transition.T3_NEGOTIATE))
    # The three meet at once: one pair negotiates, the third waits in Task 6.
    assert first["records"] == 1
    assert sorted(first["place"].tolist()) == [P4, P4, P6]
    assert np.all(sim.rho_g() <= 1e-3) and sim.net.counters["timeouts"] == 0


def test_scenario_blocked_head_on_needs_swap_and_timeout():
    # Without steering round, the winner is physically blocked by the static loser (a corridor of width
    # 2r): T4' swaps S_max times, then the record times out; nobody waits for ever.
    cfg = ConflictSettings(t_neg=200, progress_window=60, max_swaps=2)
    sim = KinematicHarness([[-2.0, 0.0], [2.0, 0.0]], [[2.0, 0.0], [-2.0, 0.0]], settings=cfg, skirt=False)
    assert sim.run(500) == []
    assert sim.net.counters["swaps"] >= 2
    assert sim.net.counters["timeouts"] >= 1


def test_scenario_1000_random_robots_keep_every_invariant():
    rng = np.random.default_rng(2024)
    start = jittered_grid(rng, 1000, spacing=1.2, jitter=0.25)
    goal = jittered_grid(rng, 1000, spacing=1.2, jitter=0.25)
    sim = KinematicHarness(start, goal)
    assert sim.run(300) == []  # check_invariants after every step
    c = sim.net.counters
    assert c["negotiated"] > 100 and c["waits"] > 100 and c["resolved"] > 0  # the run exercised the net


def test_settings_count_the_timeouts_in_steps_of_the_run():
    """T_neg, T_wait and W are 10 s, 10 s and 3 s whatever the step: 200/200/60 steps of 0.05 s, 40/40/12 of 0.25 s."""
    at_005 = ConflictSettings.from_params(ConflictParams(), 1.0, 0.05)
    assert (at_005.t_neg, at_005.t_wait, at_005.progress_window) == (200, 200, 60)
    assert at_005 == ConflictSettings.from_params(ConflictParams(), 1.0)
    at_025 = ConflictSettings.from_params(ConflictParams(), 1.0, 0.25)
    assert (at_025.t_neg, at_025.t_wait, at_025.progress_window) == (40, 40, 12)
