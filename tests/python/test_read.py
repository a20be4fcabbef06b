"""explora.open(): frames built from the store's readers agree with SQL over the same file."""
import numpy as np
import pytest

import explora
from conftest import sql


def test_trials_has_one_typed_row_per_trial_and_its_means_equal_sql(campaign_db):
    t = explora.open(campaign_db).trials()
    assert len(t) == sql(campaign_db, "SELECT count(*) FROM trials")[0][0] == 8
    assert t["robots"].dtype == np.int64 and t["exploration_time_s"].dtype == np.float64
    assert t["config.slam.ekf.gate_quantile"].dtype == np.float64
    assert set(t["config.planner.name"]) == {"nearest-frontier", "coordinated"}
    for planner, mean_time, mean_rms in sql(
            campaign_db, "SELECT planner, avg(json_extract(metrics_json, '$.exploration_time_s')), "
                         "avg(json_extract(metrics_json, '$.map_error_rms_m')) FROM trials GROUP BY planner"):
        rows = t[t.planner == planner]
        assert rows.exploration_time_s.mean() == pytest.approx(mean_time, rel=1e-12)
        assert rows.map_error_rms_m.mean() == pytest.approx(mean_rms, rel=1e-12)
    for trial_id, seed, steps in sql(campaign_db, "SELECT trial_id, seed, steps FROM trials"):
        row = t[t.trial_id == trial_id].iloc[0]
        assert row.seed == seed and row.steps == steps


def test_step_frames_equal_the_tables(campaign_db):
    db = explora.open(campaign_db)
    ids = [r[0] for r in sql(campaign_db, "SELECT trial_id FROM trials ORDER BY trial_id LIMIT 3")]
    q = ",".join("?" * len(ids))
    rs = db.robot_steps(ids)
    (count, mean_x, mean_cov), = sql(campaign_db, f"SELECT count(*), avg(est_x), avg(cov_tt) FROM robot_steps "
                                                  f"WHERE trial_id IN ({q})", *ids)
    assert len(rs) == count and rs.est_x.mean() == pytest.approx(mean_x, rel=1e-12)
    assert rs.cov_tt.mean() == pytest.approx(mean_cov, rel=1e-12)
    ts = db.team_steps(ids)
    (count, mean_nees), = sql(campaign_db, f"SELECT count(*), avg(nees) FROM team_steps WHERE trial_id IN ({q})", *ids)
    assert len(ts) == count and ts.nees.mean() == pytest.approx(mean_nees, rel=1e-12)
    ev = db.events(ids)
    by_type = dict(sql(campaign_db, f"SELECT type, count(*) FROM events WHERE trial_id IN ({q}) GROUP BY type", *ids))
    assert ev.type.value_counts().to_dict() == by_type
    plan = ev[ev.type == "PLAN"].iloc[0].data
    assert isinstance(plan, dict) and len(plan["goal"]) == 2


def test_landmarks_and_grids(campaign_db):
    db = explora.open(campaign_db)
    trial_id = sql(campaign_db, "SELECT trial_id FROM trials ORDER BY trial_id LIMIT 1")[0][0]
    lm = db.landmarks(trial_id)
    assert len(lm) == sql(campaign_db, "SELECT count(*) FROM landmarks WHERE trial_id = ?", trial_id)[0][0] > 0
    assert (lm.cov_xx > 0).all()
    (step, width, height), = sql(campaign_db, "SELECT step, width, height FROM grids WHERE trial_id = ? "
                                              "ORDER BY step DESC LIMIT 1", trial_id)
    g = db.grid(trial_id)
    assert g.step == step and g.cells.shape == (height, width) and g.cells.dtype == np.uint8
    counts = np.bincount(g.cells.ravel(), minlength=3)
    assert counts[explora.FREE] > 0 and counts[explora.OCCUPIED] > 0
    first = db.grid(trial_id, step=g.snapshot_steps[0])
    assert first.step == g.snapshot_steps[0]
    assert np.count_nonzero(first.cells) < np.count_nonzero(g.cells)  # less known at the start
    with pytest.raises(explora.InputError):
        db.robot_steps("0000000000000000")
