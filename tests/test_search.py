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
    away = lambda parent, action, nxt, depth: -depth  # deepest first, like DFS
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
