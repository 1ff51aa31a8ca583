"""Unit tests for planners.search on tiny pure-Python toy graphs."""

import json
import time
from collections import Counter, deque

from planners.search import (
    MAX_FAILURE_REASONS,
    OTHER_REASONS,
    Failure,
    FifoFrontier,
    PriorityFrontier,
    Success,
    replay,
    search,
)


class ToyProblem:
    """A graph given by a successor function, with a logging reachability oracle.

    ``reject(u, action, v)`` returns a Failure for edges the oracle refuses.
    Every call to ``reachable`` is logged as (u, action, v, outcome).
    """

    def __init__(self, start, succ, goal, reject=lambda u, a, v: None, key=lambda s: s, delay=0.0):
        self._start, self._succ, self._goal = start, succ, goal
        self._reject, self._key, self._delay = reject, key, delay
        self.log = []

    def start(self):
        return self._start

    def is_goal(self, state):
        return self._goal(state)

    def key(self, state):
        return self._key(state)

    def candidates(self, state):
        return iter(self._succ(state))

    def reachable(self, state, action, nxt):
        if self._delay:
            time.sleep(self._delay)
        outcome = self._reject(state, action, nxt) or Success(path=("path", state, action, nxt))
        self.log.append((state, action, nxt, outcome))
        return outcome


def dict_graph(adj, start, goals, rejected=()):
    """Hand-drawn graph: adj maps node -> successors; rejected edges fail on IK."""
    rejected = set(rejected)

    def reject(u, a, v):
        return Failure(f"ik: {u}->{v}", "ik") if (u, v) in rejected else None

    return ToyProblem(start, lambda s: [(f"{s}->{t}", t) for t in adj.get(s, [])], lambda s: s in goals, reject)


MOVES = (("E", 1, 0), ("N", 0, 1), ("W", -1, 0), ("S", 0, -1))


def grid(w, h, goal, walls=(), ik_bad=(), start=(0, 0)):
    """4-connected w x h grid. Entering a wall is a collision; ik_bad edges fail IK."""
    walls, ik_bad = set(walls), set(ik_bad)

    def succ(s):
        x, y = s
        return [(m, (x + dx, y + dy)) for m, dx, dy in MOVES if 0 <= x + dx < w and 0 <= y + dy < h]

    def reject(u, a, v):
        if v in walls:
            return Failure(f"collision: wall at {v}", "collision")
        if (u, v) in ik_bad:
            return Failure(f"ik: right arm, {u}->{v}", "ik")
        return None

    return ToyProblem(start, succ, lambda s: s == goal, reject)


WALLS = [(2, 0), (2, 1), (2, 2), (2, 3), (4, 2), (4, 3), (4, 4), (4, 5)]
IK_BAD = [((1, 4), (2, 4)), ((3, 0), (4, 0))]


def walled_grid():
    return grid(6, 6, (5, 5), WALLS, IK_BAD)


def true_shortest(problem):
    """Independent BFS over edges the oracle accepts (uses a fresh, unlogged call)."""
    start = problem.start()
    dist, queue = {problem.key(start): 0}, deque([start])
    while queue:
        s = queue.popleft()
        if problem.is_goal(s):
            return dist[problem.key(s)]
        for a, t in problem.candidates(s):
            if problem.key(t) not in dist and not isinstance(problem._reject(s, a, t), Failure):
                dist[problem.key(t)] = dist[problem.key(s)] + 1
                queue.append(t)
    return None


def assert_valid_plan(problem, result):
    """The plan chains start -> goal through accepted edges, carrying the oracle's paths."""
    assert result.solved
    plan = result.plan
    assert plan[0].state_before == problem.start()
    assert problem.is_goal(plan[-1].state_after)
    for a, b in zip(plan, plan[1:]):
        assert a.state_after == b.state_before
    accepted = {(u, act, v): out for u, act, v, out in problem.log if isinstance(out, Success)}
    for step in plan:
        assert (step.state_before, step.action, step.state_after) in accepted
        assert step.path is accepted[(step.state_before, step.action, step.state_after)].path


class RecordingFrontier(FifoFrontier):
    """FIFO that remembers every pushed edge."""

    def __init__(self):
        super().__init__()
        self.pushed = []

    def push(self, edge, depth):
        assert depth == edge.depth
        self.pushed.append(edge)
        super().push(edge, depth)


class LifoFrontier:
    """Depth-first order, used only to show BFS's plan is genuinely shorter."""

    def __init__(self):
        self._stack = []

    def push(self, edge, depth):
        self._stack.append(edge)

    def pop(self):
        return self._stack.pop()

    def __len__(self):
        return len(self._stack)


def manhattan_to(goal):
    return lambda parent, action, nxt, depth: abs(nxt[0] - goal[0]) + abs(nxt[1] - goal[1])


# Short route S-A-G and a long detour S-B-C-D-G.
DETOUR = {"S": ["A", "B"], "A": ["G"], "B": ["C"], "C": ["D"], "D": ["G"]}


def test_bfs_finds_shortest_plan_where_dfs_does_not():
    dfs_problem = dict_graph(DETOUR, "S", {"G"})
    assert len(search(dfs_problem, LifoFrontier()).plan) == 4  # the detour

    problem = dict_graph(DETOUR, "S", {"G"})
    result = search(problem)
    assert result.status == "solved"
    assert [s.state_after for s in result.plan] == ["A", "G"]
    assert_valid_plan(problem, result)


def test_bfs_shortest_on_grid_with_rejections():
    problem = walled_grid()
    result = search(problem, FifoFrontier())
    assert_valid_plan(problem, result)
    assert len(result.plan) == true_shortest(walled_grid())


def test_rejected_edges_unused_and_outcome_counts_match_oracle_log():
    problem = walled_grid()
    result = search(problem)
    assert result.solved
    used = {(s.state_before, s.state_after) for s in result.plan}
    assert not used & set(IK_BAD)
    assert not {s.state_after for s in result.plan} & set(WALLS)

    kinds = Counter("ok" if isinstance(o, Success) else o.kind for *_, o in problem.log)
    assert kinds["ik"] > 0 and kinds["collision"] > 0
    st = result.stats
    assert st.checks_by_outcome == dict(kinds)
    assert st.reachability_checks == len(problem.log)
    assert st.failure_reasons == Counter(o.reason for *_, o in problem.log if isinstance(o, Failure))
    assert st.nodes_reached == kinds["ok"] + 1  # every accepted edge reaches a new node, plus start


def test_infeasible_problem_is_exhausted():
    # Column x=2 is all wall: the goal side is cut off.
    problem = grid(5, 3, (4, 2), walls=[(2, 0), (2, 1), (2, 2)])
    result = search(problem)
    assert result.status == "exhausted" and not result.solved
    assert result.plan == []
    assert result.stats.nodes_reached == 6  # the 2x3 block left of the wall
    assert result.stats.checks_by_outcome["collision"] == 3
    assert result.stats.reachability_checks == len(problem.log)


def line(delay=0.0):
    """An endless line 0 -> 1 -> 2 -> ... with no goal: only a budget can stop it."""
    return ToyProblem(0, lambda n: [("step", n + 1)], lambda n: False, delay=delay)


def test_expansion_budget():
    result = search(line(), max_expansions=3)
    assert result.status == "budget" and "expansion" in result.reason
    assert result.stats.expansions == 3
    assert result.stats.reachability_checks == 3

    zero = search(line(), max_expansions=0)
    assert zero.status == "budget" and zero.stats.reachability_checks == 0


def test_time_budget():
    # The expansion cap only bounds the runtime (~4 s) if the time budget were ignored.
    result = search(line(delay=0.002), time_limit=0.05, max_expansions=2000)
    assert result.status == "budget" and "time" in result.reason
    assert 0 < result.stats.reachability_checks < 1000
    assert result.stats.wall_s >= 0.05


def test_start_already_goal():
    problem = dict_graph(DETOUR, "S", {"S"})
    result = search(problem)
    assert result.solved and result.plan == []
    assert result.stats.reachability_checks == 0 and result.stats.expansions == 0
    assert problem.log == []


def test_dedup_by_key_checks_hub_once():
    # States are (name, via); key is the name, so ("H", i) for every i is one node.
    def succ(s):
        name, _ = s
        if name == "S":
            return [(f"to X{i}", (f"X{i}", "S")) for i in range(5)]
        if name.startswith("X"):
            return [("back", ("S", name)), ("to H", ("H", name))]
        if name == "H":
            return [("to G", ("G", "H"))]
        return []

    problem = ToyProblem(("S", None), succ, lambda s: s[0] == "G", key=lambda s: s[0])
    frontier = RecordingFrontier()
    result = search(problem, frontier)
    assert_valid_plan(problem, result)
    assert [s.state_after[0] for s in result.plan] == ["X0", "H", "G"]
    assert sum(1 for _, _, v, _ in problem.log if v[0] == "H") == 1
    # 5 "back" candidates to the reached start, and 4 stale X_i -> H edges popped after H was reached.
    assert result.stats.duplicates_skipped == 9
    assert result.stats.reachability_checks == 5 + 1 + 1
    # Edges back to the reached start never enter the frontier.
    assert not [e for e in frontier.pushed if e.nxt[0] == "S"]
    assert len(frontier.pushed) == 5 + 5 + 1
    assert [e.depth for e in frontier.pushed] == [1] * 5 + [2] * 5 + [3]


def test_perfect_heuristic_checks_fewer_than_bfs():
    goal = (7, 7)
    bfs_problem, greedy_problem = grid(8, 8, goal), grid(8, 8, goal)
    bfs = search(bfs_problem)
    greedy = search(greedy_problem, PriorityFrontier(manhattan_to(goal)))
    assert_valid_plan(greedy_problem, greedy)
    assert greedy.stats.reachability_checks < bfs.stats.reachability_checks
    assert greedy.stats.reachability_checks == 14  # straight to the goal, no wasted check


def test_adversarial_heuristic_is_still_complete():
    problems = [
        lambda: walled_grid(),
        lambda: dict_graph(DETOUR, "S", {"G"}),
        lambda: dict_graph(DETOUR, "S", {"G"}, rejected=[("A", "G")]),
        lambda: dict_graph(DETOUR, "S", {"G"}, rejected=[("A", "G"), ("C", "D")]),
        lambda: grid(5, 3, (4, 2), walls=[(2, 0), (2, 1), (2, 2)]),
    ]
    away = lambda parent, action, nxt, depth: -depth  # deepest first, like DFS  # noqa: E731
    for make in problems:
        bfs = search(make())
        problem = make()
        adversarial = search(problem, PriorityFrontier(away))
        assert adversarial.status == bfs.status
        if bfs.solved:
            assert_valid_plan(problem, adversarial)


def test_priority_ties_break_by_insertion_order():
    fifo_problem, prio_problem = walled_grid(), walled_grid()
    search(fifo_problem)
    search(prio_problem, PriorityFrontier(lambda *_: 0.0))
    assert [e[:3] for e in prio_problem.log] == [e[:3] for e in fifo_problem.log]


def test_deterministic():
    def run():
        problem = walled_grid()
        result = search(problem, PriorityFrontier(manhattan_to((5, 5))))
        stats = result.stats.as_dict()
        del stats["wall_s"]
        return result.plan, stats, problem.log

    assert run() == run()


def test_on_progress_called_once_per_check():
    seen = []
    result = search(walled_grid(), on_progress=lambda st: seen.append(st.reachability_checks))
    assert seen == list(range(1, result.stats.reachability_checks + 1))


def test_failure_reasons_are_bounded_and_stats_json_safe():
    n = MAX_FAILURE_REASONS + 20
    problem = ToyProblem(
        "root",
        lambda s: [(i, f"leaf{i}") for i in range(n)] if s == "root" else [],
        lambda s: False,
        reject=lambda u, a, v: Failure(f"motion: no path to {v}", "motion"),
    )
    result = search(problem)
    assert result.status == "exhausted"
    reasons = result.stats.failure_reasons
    assert len(reasons) == MAX_FAILURE_REASONS + 1 and reasons[OTHER_REASONS] == 20
    assert sum(reasons.values()) == n == result.stats.checks_by_outcome["motion"]
    json.dumps(result.stats.as_dict())


# Capped checks and relaxation: complete in the limit ---------------------------------
class CappedGrid(ToyProblem):
    """A grid whose edges in `needs` pass only once the sampling cap reaches their value.

    Below it they are refused as capped (more samples might find a way); `relax()`
    doubles the cap, as the stance graph's IntersectionIndex does.
    """

    def __init__(self, w, h, goal, needs, walls=(), relaxable=True, start=(0, 0)):
        base = grid(w, h, goal, walls, start=start)
        super().__init__(base._start, base._succ, base._goal, base._reject)
        self.needs, self.cap, self.seen_cap = dict(needs), 1, False
        if relaxable:
            self.relax = self._relax

    def reachable(self, state, action, nxt):
        need = self.needs.get((state, nxt), 1)
        if need > self.cap:
            self.seen_cap = True
            out = Failure(f"ik: {state}->{nxt} with {self.cap} samples", "ik", capped=True)
            self.log.append((state, action, nxt, out))
            return out
        return super().reachable(state, action, nxt)

    def _relax(self):
        if not self.seen_cap:
            return False
        self.cap *= 2
        self.seen_cap = False
        return True

    def caps(self):
        return f"sampling cap {self.cap}"


# The only way through the wall column x=2 is (1,1)->(2,1), which needs 4 samples.
CUT = [(2, 0), (2, 2)]
DOOR = {((1, 1), (2, 1)): 4}


def test_capped_refusals_are_retried_after_relaxing_until_solved():
    problem = CappedGrid(5, 3, (4, 2), DOOR, walls=CUT)
    result = search(problem)
    assert_valid_plan(problem, result)
    assert result.stats.relaxations == 2 and problem.cap == 4
    door = [o for u, _, v, o in problem.log if (u, v) == ((1, 1), (2, 1))]
    assert [isinstance(o, Success) for o in door] == [False, False, True]  # checked at caps 1, 2, 4
    assert ((1, 1), (2, 1)) in {(s.state_before, s.state_after) for s in result.plan}
    assert result.stats.as_dict()["relaxations"] == 2


def test_nothing_capped_is_no_goal_reachable_with_a_summary():
    problem = CappedGrid(5, 3, (4, 2), {}, walls=[(2, 0), (2, 1), (2, 2)])
    result = search(problem)
    assert result.status == "exhausted" and result.stats.relaxations == 0
    assert result.reason.startswith("frontier exhausted: no goal state is reachable")
    assert "3 of 8 checks failed (3 collision); e.g. collision: wall at (2, 0)" in result.reason


def test_budget_ending_while_capped_says_at_which_cap():
    # The door never opens: only the check budget stops the relaxing.
    problem = CappedGrid(5, 3, (4, 2), {((1, 1), (2, 1)): float("inf")}, walls=CUT)
    result = search(problem, max_checks=40)
    assert result.status == "budget" and result.stats.reachability_checks == 40
    assert f"check budget exhausted at sampling cap {problem.cap}" in result.reason and problem.cap > 4
    assert "no goal state is reachable" not in result.reason


def test_capped_refusals_without_relax_are_not_called_unreachable():
    problem = CappedGrid(5, 3, (4, 2), DOOR, walls=CUT, relaxable=False)
    result = search(problem)
    assert result.status == "exhausted" and "cannot be raised" in result.reason
    assert "no goal state is reachable" not in result.reason


def test_check_budget():
    result = search(line(), max_checks=5)
    assert result.status == "budget" and "check budget" in result.reason
    assert result.stats.reachability_checks == 5


# On the chair ------------------------------------------------------------------------
def test_infeasible_placement_says_why():
    from dataclasses import replace

    from foldenv.model.task import load_task
    from foldenv.planning.plan_task import plan_task

    task = load_task()
    far = replace(task, scene=replace(task.scene, robot=replace(task.scene.robot, x=5.0)))
    result = plan_task(far, "bfs").search
    n = 2 * len(task.scene.grasps)  # every grasp, by either gripper
    assert result.status == "exhausted" and result.stats.relaxations == 0
    assert (f"no goal state is reachable (no grasp reachable from this placement: {n} of {n} checks failed "
            f"({n} ik); e.g. out of reach: grasp") in result.reason, result.reason


def _four_shipped_grasps(tmp_path):
    """A grasp file with four of the shipped grasps: fewer ways round a capped intersection."""
    import yaml

    from foldenv.model.task import DEFAULT_GRASPS

    keep = ("seat_right_edge_12", "backrest_top_right", "seat_right_edge_38", "back_right_tube_55")
    data = yaml.safe_load(DEFAULT_GRASPS.read_text())
    data["grasps"] = [g for g in data["grasps"] if g["id"] in keep]
    grasps = tmp_path / "grasps.yaml"
    grasps.write_text(yaml.safe_dump(data))
    return grasps


def test_a_task_cap_one_cannot_solve_is_solved_by_relaxing(tmp_path):
    # Robot turned and set back from the chair, four of the shipped grasps, goal: seat up 0.5 rad.
    # At one sample per intersection the frontier empties (each first IK solution collides or
    # has no path); the default settings double the cap and solve it.
    from foldenv.model.task import task_from_dict
    from foldenv.planning.plan_io import plan_document
    from foldenv.planning.plan_task import plan_task
    from foldenv.validate.replay import validate_plan

    grasps = _four_shipped_grasps(tmp_path)
    task = task_from_dict({"name": "turned_away", "object": {"grasps": str(grasps)},
                           "robot": {"base": {"x": -0.1, "y": -0.85, "yaw": 1.8}, "torso": 0.15},
                           "start": "unfolded", "goal": {"seat_hinge": 0.5}}, "<test>")
    assert task.budget.samples_per_intersection == 1
    result = plan_task(task, "bfs")
    assert result.solved and result.search.stats.relaxations >= 1, result.search.reason
    assert validate_plan(plan_document(result)) == []


def test_a_search_out_of_time_does_not_spin_on_relaxing(tmp_path):
    """Grasp sampling stops at the search's deadline: that must end the search, not count as a
    cap to raise (one clock, from plan_task's start, for sampling, arm queries and the search)."""
    from foldenv.model.task import task_from_dict
    from foldenv.planning.plan_task import plan_task

    grasps = _four_shipped_grasps(tmp_path)
    task = task_from_dict({"name": "set_back", "object": {"grasps": str(grasps)},
                           "robot": {"base": {"x": 0.05, "y": -0.95, "yaw": 1.57}, "torso": 0.15},
                           "start": "unfolded", "goal": {"seat_hinge": 0.5}, "planner": {"time_limit": 3}}, "<test>")
    result = plan_task(task, "bfs")
    s = result.search
    assert s.status == "budget" and "time budget exhausted at sampling cap" in s.reason, s.reason
    # Each relaxation doubles the sampling; 3 s buys a dozen at most (a spinning search made hundreds).
    assert 1 <= s.stats.relaxations <= 12, s.stats.relaxations


def test_replay_checks_the_given_actions_in_order_and_relaxes_capped_ones():
    # E, E through the door (needs cap 4), E, E, N, N: the known plan, checked as given.
    problem = CappedGrid(5, 3, (4, 2), DOOR, walls=CUT, start=(0, 1))
    result = replay(problem, ["E", "E", "E", "E", "N"], max_checks=20)
    assert result.solved, result.reason
    assert [s.action for s in result.plan] == ["E", "E", "E", "E", "N"]
    assert result.stats.relaxations == 2  # the door, at caps 1, 2 and 4
    assert [(u, a) for u, a, _, _ in problem.log] == [((0, 1), "E"), ((1, 1), "E"), ((1, 1), "E"), ((1, 1), "E"),
                                                     ((2, 1), "E"), ((3, 1), "E"), ((4, 1), "N")]


def test_replay_skips_what_is_no_longer_a_candidate_and_says_which_action_fails():
    # From (4, 0) "E" leads off the grid (no such candidate): skipped; "N" is checked.
    assert replay(grid(5, 3, (4, 1), start=(4, 0)), ["E", "N"]).solved
    failed = replay(grid(5, 3, (4, 2), walls=[(1, 0)]), ["E", "E"])
    assert failed.status == "exhausted" and not failed.plan
    assert failed.reason == "replayed action E fails: collision: wall at (1, 0)"
    short = replay(grid(5, 3, (4, 2)), ["E"])
    assert short.status == "exhausted" and short.reason == "the replayed actions end short of the goal"
    budget = replay(CappedGrid(5, 3, (4, 2), {((0, 0), (1, 0)): float("inf")}), ["E"], max_checks=5)
    assert budget.status == "budget" and budget.stats.reachability_checks == 5


class JumpGrid(ToyProblem):
    """A grid whose problem also answers target(): "E2" jumps two cells east, which no candidate names
    (as a fold to a stop a search's fold stopped at: not a fold target the stance graph offers)."""

    def target(self, state, action):
        return (state[0] + 2, state[1]) if action == "E2" else None


def test_replay_goes_to_a_target_no_candidate_names_and_keeps_the_steps_before_a_failure():
    plain = grid(5, 3, (2, 2))
    jumping = JumpGrid(plain.start(), plain._succ, plain._goal, plain._reject)
    result = replay(jumping, ["E2", "N", "N"])
    assert result.solved and [s.state_after for s in result.plan] == [(2, 0), (2, 1), (2, 2)]
    assert replay(plain, ["E2", "N", "N"]).reason == "the replayed actions end short of the goal"  # E2 skipped
    walled = grid(5, 3, (2, 2), walls=[(2, 2)])
    failed = replay(JumpGrid(walled.start(), walled._succ, walled._goal, walled._reject), ["E2", "N", "N"])
    assert not failed.solved and not failed.plan
    assert [(s.action, s.state_after) for s in failed.partial] == [("E2", (2, 0)), ("N", (2, 1))]  # a search goes on from (2, 1)
