"""Strategies written in Python run like built-in ones, record their source, and fail alone."""
import importlib.util

import numpy as np
import pytest

import explora
from conftest import sql
from explora.strategies import NearestFrontier


class Broken(explora.DeliberativePlanner):
    def choose_goal(self, view):
        raise ValueError("deliberately broken strategy")


explora.register_strategy(NearestFrontier, "nearest-python")
explora.register_strategy(Broken, "broken-python")


@pytest.mark.parametrize("robots", [1, 3])
def test_a_python_strategy_explores_small_as_its_cpp_twin(tmp_path, robots):
    db = str(tmp_path / "t.db")
    py = explora.run("small", planner="nearest-python", robots=robots, slam="none", seed=5, db=db)
    cpp = explora.run("small", planner="nearest-frontier", robots=robots, slam="none", seed=5, db=db)
    assert py.status == "finished" and py.termination == "done" and py.explored_fraction > 0.97
    for key in ("exploration_time_s", "steps", "path_length_m", "explored_fraction", "collisions"):
        assert py[key] == cpp[key], key
    events = explora.open(db).events(py.trial_id)
    source = events[events.type == "STRATEGY_SOURCE"].iloc[0].data
    assert source["language"] == "python" and len(source["source_hash"]) == 16


def test_an_edited_strategy_gets_a_new_trial_id(tmp_path):
    ids = []
    for i, rule in enumerate(["min", "max"]):
        f = tmp_path / f"strategy_{i}.py"
        f.write_text("import numpy as np\nimport explora\n"
                     "class Edited(explora.DeliberativePlanner):\n"
                     "    def choose_goal(self, view):\n"
                     "        costs = view.path_costs().ravel()\n"
                     "        reps = [int(c) for c in view.representatives if np.isfinite(costs[c])]\n"
                     f"        return {rule}(reps, key=lambda c: costs[c]) if reps else None\n")
        spec = importlib.util.spec_from_file_location(f"strategy_{i}", f)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        explora.register_strategy(module.Edited, "edited-python")
        ids.append(explora.run("small", planner="edited-python", robots=1, slam="none", seed=1,
                               db=str(tmp_path / "t.db")).trial_id)
    assert ids[0] != ids[1]
    assert sql(str(tmp_path / "t.db"), "SELECT count(*) FROM trials")[0][0] == 2


def test_an_exception_fails_that_trial_with_its_traceback_and_the_campaign_goes_on(tmp_path):
    campaign = tmp_path / "c.yaml"
    campaign.write_text("name: python-strategies\nscenarios: [small]\nplanners: [broken-python, nearest-python]\n"
                        "slam: [none]\nrobots: [1, 3]\nseeds: [1]\n")
    db = str(tmp_path / "c.db")
    counts = explora.campaign(str(campaign), db=db, jobs=2)
    assert counts["failed"] == 2 and counts["finished"] == 2 and counts["errors"] == 0
    for planner, status, reason in sql(db, "SELECT planner, status, reason FROM trials"):
        if planner == "broken-python":
            assert status == "failed"
            assert "Traceback" in reason and "deliberately broken strategy" in reason and "choose_goal" in reason
        else:
            assert status == "finished"


def test_a_view_kept_after_its_call_refuses_to_be_read(tmp_path):
    class Keeper(explora.DeliberativePlanner):
        kept = None

        def choose_goal(self, view):
            if Keeper.kept is not None:
                Keeper.kept.grid  # raises: the old view belongs to a finished call
            Keeper.kept = view
            costs = view.path_costs().ravel()
            reps = [int(c) for c in view.representatives if np.isfinite(costs[c])]
            return reps[0] if reps else None

    explora.register_strategy(Keeper, "keeper-python")
    r = explora.run("small", planner="keeper-python", robots=1, slam="none", seed=1, db=str(tmp_path / "t.db"))
    assert r.status == "failed" and "finished choose_goal call" in r.reason
