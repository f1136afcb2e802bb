"""An example planner for meltran_viz: step to the middle of the widest landing area (the most room from every edge).

Run it:  meltran-viz walk paper_stairs --planner examples.my_planner:plan
"""

from meltran_viz.intervals import IntervalSet
from meltran_viz.planner import paper
from meltran_viz.planning import Plan, View


def plan(view: View) -> Plan:
    """P1 in the middle of the widest part of S1, P2 in the middle of the widest part of S2 (§6.3's sets)."""
    p = view.params
    s1 = view.m & IntervalSet.of(view.x + p.s_min, view.x + p.s_max)
    for a, b in sorted(s1, key=lambda i: i[0] - i[1]):  # widest first
        p1, z1 = (a + b) / 2, view.height_at((a + b) / 2)
        if z1 is None or abs(z1 - view.z) > p.max_step_height:
            continue
        if p1 >= view.goal:
            return Plan("goal", p1, None, f"middle of S1 at {p1:.3f} m reaches the goal")
        for a2, b2 in sorted(view.m & IntervalSet.of(p1 + p.s_min, p1 + p.s_max), key=lambda i: i[0] - i[1]):
            z2 = view.height_at((a2 + b2) / 2)
            if z2 is not None and abs(z2 - z1) <= p.max_step_height:
                return Plan("walk", p1, (a2 + b2) / 2, f"middle of S1: P1 = {p1:.3f} m")
    return paper(view)  # no two-step plan here: the paper's stepping gait or safe stop
