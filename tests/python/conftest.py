"""Fixtures of the Python module's tests (ctest runs them with PYTHONPATH=build/python and
EXPLORA_CLI=the explora program of the same build)."""
import os
import shutil
import sqlite3

import pytest

import explora


@pytest.fixture
def cli():
    path = os.environ.get("EXPLORA_CLI") or shutil.which("explora")
    if not path:
        pytest.fail("EXPLORA_CLI is not set: run these tests through ctest, which sets it")
    return path


def cli_environment():
    """The environment for the explora program: without the LD_PRELOAD of the sanitized build's
    Python tests (the program links its own ASan runtime, and two runtimes refuse to start)."""
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    return env


def sql(db, query, *args):
    with sqlite3.connect(db) as c:
        return c.execute(query, args).fetchall()


@pytest.fixture(scope="session")
def campaign_db(tmp_path_factory):
    """A small real campaign: 2 strategies x 1 and 2 robots x 2 seeds on `small` with the EKF."""
    d = tmp_path_factory.mktemp("campaign")
    (d / "c.yaml").write_text("name: python-read\nscenarios: [small]\nplanners: [nearest-frontier, coordinated]\n"
                              "slam: [ekf]\nrobots: [1, 2]\nseeds: [1, 2]\n")
    db = str(d / "c.db")
    counts = explora.campaign(str(d / "c.yaml"), db=db, jobs=2)
    assert counts["finished"] == 8, counts
    return db
