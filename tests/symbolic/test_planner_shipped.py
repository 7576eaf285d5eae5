"""The planner on every shipped ``kind: symbolic`` domain and each of its users."""

from pathlib import Path

import pytest

from tamp.symbolic.planner import SymbolicPlanner
from tamp.yamlsource import YMap, load_file

DOMAINS = Path(__file__).resolve().parents[2] / "domains"


def _symbolic_domain_files():
    out = []
    for path in sorted(DOMAINS.glob("*/domain.yaml")):
        node = load_file(path, "domain file")
        # finite-horizon domains (canal_shoe) have their own planner and test (test_canal_shoe.py)
        if isinstance(node, YMap) and node.get("kind", "symbolic") == "symbolic" and node.get("horizon") is None:
            out.append(path)
    return out


def _cases():
    return [(p, u) for p in _symbolic_domain_files() for u in sorted((p.parent / "users").glob("*.yaml"))]


@pytest.mark.parametrize("path,user_file", _cases(), ids=lambda x: f"{x.parent.name}/{x.stem}" if x.name != "domain.yaml" else x.parent.name)
def test_search_equals_vi_and_the_policy_reaches_the_goal_on_shipped_domains(path, user_file):
    from tamp.symbolic.loader import load_symbolic
    from tamp.symbolic.users import load_user

    domain, _ = load_symbolic(load_file(path, "domain file"), path)
    user = load_user(user_file, domain)
    vi = SymbolicPlanner(domain, user, "vi").compute(domain.init)
    search = SymbolicPlanner(domain, user, "search").compute(domain.init)
    assert abs(vi.stats.value - search.stats.value) < 1e-6
    assert vi.stats.goal_probability > 0.9
    # paper, eq. (1): with the shipped penalties every motion follows the user's speed and verbosity
    motions = [r.step for r in vi.table() if r.step and r.step.motion]
    assert motions, "the policy should contain motion steps"
    assert all((m.speed, m.verbosity) == (user.speed, user.verbosity) for m in motions)

def test_there_is_at_least_one_shipped_symbolic_domain():
    assert _cases()
