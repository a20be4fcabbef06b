"""explora.run(): the same trial as `explora run`, the read-back, located errors, Ctrl-C."""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import pytest

import explora
from conftest import cli_environment, sql


def test_run_gives_the_fields_and_bits_of_the_cli(tmp_path, cli):
    args = dict(planner="coordinated", robots=2, slam="ekf", seed=3)
    r = explora.run("small", config={"slam": {"ekf": {"association": "known"}}}, db=str(tmp_path / "py.db"), **args)
    out = subprocess.run([cli, "run", "small", "--planner", "coordinated", "--robots", "2", "--slam", "ekf",
                          "--seed", "3", "--set", "slam.ekf.association=known", "--db", str(tmp_path / "cli.db"),
                          "--json"], check=True, capture_output=True, text=True, env=cli_environment()).stdout
    from_cli = json.loads(out)
    from_python = r.to_dict()
    # the databases differ, and so may the builds of the two programs when only one was rebuilt
    for key in ("db", "code_version"):
        from_cli.pop(key), from_python.pop(key)
    assert from_python == from_cli  # every field, floats compared exactly
    assert r.code_version == explora.code_version
    assert r.status == "finished" and r.robots == 2 and r.slam == "ekf"


def test_a_recorded_trial_is_read_back_with_the_same_result(tmp_path):
    db = str(tmp_path / "t.db")
    first = explora.run("small", robots=1, slam="none", seed=4, db=db)
    again = explora.run("small", robots=1, slam="none", seed=4, db=db)
    assert not first.already_recorded and again.already_recorded
    a, b = first.to_dict(), again.to_dict()
    a.pop("already_recorded"), b.pop("already_recorded")
    assert a == b
    assert sql(db, "SELECT count(*) FROM trials")[0][0] == 1


def test_bad_input_raises_the_located_error(tmp_path):
    with pytest.raises(explora.InputError) as e:
        explora.run("small", config={"slam.ekf.association": "bogus"}, db=str(tmp_path / "t.db"))
    assert e.value.key == "slam.ekf.association" and e.value.value == "bogus"
    assert "appearance" in e.value.rule and isinstance(e.value, ValueError)

    config = tmp_path / "trial.yaml"
    config.write_text("robots: 2\nslam:\n  ekf:\n    gate_quantile: 2.5\n")
    with pytest.raises(explora.InputError) as e:
        explora.run("small", config_file=str(config), db=str(tmp_path / "t.db"))
    assert e.value.file == str(config) and e.value.line == 4 and e.value.key.endswith("gate_quantile")
    assert str(config) in str(e.value)

    with pytest.raises(explora.InputError) as e:
        explora.run(str(tmp_path / "missing.scenario"), db=str(tmp_path / "t.db"))
    assert "missing.scenario" in str(e.value)
    with pytest.raises(explora.InputError):
        explora.run("small", planner="no-such-strategy", db=str(tmp_path / "t.db"))
    with pytest.raises(explora.InputError):
        explora.open(str(tmp_path / "not-a-dir" / "x.db"))


def _count(db, query):
    try:
        return sql(db, query)[0][0]
    except sqlite3.Error:  # not created yet, or its schema not yet written
        return 0


def _interrupt(code, db, ready):
    """Runs `code` in a fresh interpreter, sends SIGINT once `ready` (an SQL count over `db`) is
    positive, and returns (exit code, stderr, seconds from the signal to the exit)."""
    p = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while _count(db, ready) == 0:
        assert p.poll() is None, "the child ended before it could be interrupted: " + p.stderr.read()
        assert time.monotonic() < deadline, "the child never got ready"
        time.sleep(0.1)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    return p.returncode, err, time.monotonic() - sent


def test_ctrl_c_stops_a_run_and_leaves_the_trial_running(tmp_path):
    db = str(tmp_path / "t.db")
    # 5 robots on `blocks` with the EKF runs for tens of seconds; the signal comes once its first
    # steps are in the store
    rc, err, after = _interrupt(f"""
        import explora
        explora.run("blocks", robots=5, slam="ekf", seed=1, db={db!r})
        """, db, "SELECT count(*) FROM team_steps")
    assert rc != 0 and "KeyboardInterrupt" in err, err
    assert after < 30
    assert sql(db, "SELECT status FROM trials") == [("running",)]
    # the next run of the same trial replaces it (checked by the store's own tests); here only
    # that the interrupted one is not read back as a result
    assert sql(db, "SELECT count(*) FROM trials WHERE status IN ('finished', 'failed')")[0][0] == 0


def test_ctrl_c_stops_a_campaign_and_keeps_every_finished_trial(tmp_path):
    db = str(tmp_path / "c.db")
    campaign = tmp_path / "c.yaml"
    campaign.write_text("name: interrupted\nscenarios: [small]\nplanners: [nearest-frontier]\nslam: [ekf]\n"
                        "robots: [3]\nseeds: {count: 400}\n")
    rc, err, _ = _interrupt(f"""
        import explora
        explora.campaign({str(campaign)!r}, db={db!r}, jobs=1)
        """, db, "SELECT count(*) FROM trials WHERE status = 'finished'")
    assert rc != 0 and "KeyboardInterrupt" in err, err
    done = sql(db, "SELECT count(*) FROM trials WHERE status = 'finished'")[0][0]
    assert 0 < done < 400
    # the trial running at the signal finished and was kept; none was left half-recorded
    assert sql(db, "SELECT count(*) FROM trials WHERE status != 'finished'")[0][0] == 0
