"""explora from Python: run trials and campaigns, read every recorded step into pandas, draw
frames, and write exploration strategies in Python (docs/python.md).

    import explora
    explora.campaign("campaigns/demo.yaml", db="demo.db")
    trials = explora.open("demo.db").trials()        # one row per trial, typed columns
"""

import hashlib as _hashlib
import inspect as _inspect
import json as _json

import numpy as _np

from . import _explora
from .errors import Error, InputError

__all__ = ["run", "campaign", "open", "render", "Result", "Database", "Grid", "Image", "DeliberativePlanner",
           "register_strategy", "Error", "InputError", "UNKNOWN", "FREE", "OCCUPIED", "code_version"]

code_version = _explora.code_version
UNKNOWN, FREE, OCCUPIED = 0, 1, 2  # the cell states of grids (docs/schema.md)


def _overrides(config, prefix=""):
    """{"slam": {"ekf": {"association": "known"}}} or {"slam.ekf.association": "known"} as the
    key.path=value assignments of `explora run --set` (values as YAML; JSON is YAML)."""
    out = []
    for key, value in (config or {}).items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            out += _overrides(value, path + ".")
        elif isinstance(value, str):
            out.append(f"{path}={value}")
        else:
            out.append(f"{path}={_json.dumps(value)}")
    return out


class Result:
    """One trial's result: the fields of `explora run --json` as attributes (and items)."""

    def __init__(self, fields):
        self._fields = fields

    def __getattr__(self, name):
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, name):
        return self._fields[name]

    def __dir__(self):
        return list(self._fields) + ["to_dict"]

    def to_dict(self):
        return dict(self._fields)

    def __repr__(self):
        f = self._fields
        return (f"Result(trial_id={f['trial_id']!r}, scenario={f['scenario']!r}, planner={f['planner']!r}, "
                f"slam={f['slam']!r}, robots={f['robots']}, seed={f['seed']}, status={f['status']!r}, "
                f"termination={f['termination']!r}, exploration_time_s={f['exploration_time_s']})")


def run(scenario, planner=None, robots=None, slam=None, seed=None, config=None, config_file=None,
        db="explora.db", memory_budget_mb=4096.0):
    """Runs one trial as `explora run` does and records every step in `db`; a trial already
    recorded there with the same inputs is read back. `config` holds field overrides, nested or
    dotted ({"slam.ekf.association": "known"}). Bad input raises InputError; Ctrl-C stops the
    trial (left 'running' in the store, replaced by the next run) and raises KeyboardInterrupt."""
    text = _explora._run(str(scenario), planner or "", int(robots or 0), slam or "",
                         None if seed is None else int(seed), str(config_file or ""), _overrides(config), str(db),
                         float(memory_budget_mb))
    return Result(_json.loads(text))


def campaign(file, db="campaign.db", jobs=0, shard=None, memory_budget_mb=4096.0):
    """Runs a campaign file as `explora campaign run` does (resumable: trials already in `db` are
    skipped) on `jobs` worker threads (0: one per core) and returns its counts. Ctrl-C: no new
    trial starts, the running ones finish and are kept, then KeyboardInterrupt."""
    return _explora._campaign(str(file), str(db), int(jobs), shard or "", float(memory_budget_mb))


class Grid:
    """One recorded grid snapshot: `cells` is a (height, width) uint8 array of UNKNOWN / FREE /
    OCCUPIED with row 0 at the lowest y; `origin` (m) is the lower-left corner, `resolution` m per
    cell. `extent` suits matplotlib: imshow(g.cells, origin="lower", extent=g.extent)."""

    def __init__(self, fields):
        self.cells = fields["cells"]
        self.step = fields["step"]
        self.origin = fields["origin"]
        self.resolution = fields["resolution"]
        self.snapshot_steps = fields["snapshot_steps"]

    @property
    def extent(self):
        h, w = self.cells.shape
        x0, y0 = self.origin
        return (x0, x0 + w * self.resolution, y0, y0 + h * self.resolution)

    def __repr__(self):
        h, w = self.cells.shape
        return f"Grid(step={self.step}, {w}x{h} cells of {self.resolution} m, origin={self.origin})"


class Database:
    """A recorded database, read-only. Every frame is built in C++ from the store's readers."""

    def __init__(self, path):
        self._db = _explora._Database(str(path))
        self.path = self._db.path

    def trials(self):
        """One row per trial: identity, status, every metric, and every configuration field as
        `config.<dotted path>`, each as a typed column."""
        return self._db.trials()

    def team_steps(self, ids):
        """One row per trial and step: explored fraction, SLAM counts, association, NEES."""
        return self._db.team_steps(ids)

    def robot_steps(self, ids):
        """One row per trial, step and robot: true and estimated pose, covariance, command."""
        return self._db.robot_steps(ids)

    def events(self, ids):
        """One row per recorded event (PLAN, END, ...), its data as a dict."""
        return self._db.events(ids)

    def landmarks(self, trial_id):
        """The final landmark estimates of one trial with their covariances."""
        return self._db.landmarks(trial_id)

    def grid(self, trial_id, step=None):
        """The grid snapshot at or before `step` (the last one when None)."""
        return Grid(self._db.grid(trial_id, step))

    def __repr__(self):
        return f"explora.Database({self.path!r})"


def open(db):  # noqa: A001 (the name the API promises)
    """Opens a recorded database for reading (InputError when it is not an explora store)."""
    return Database(db)


class Image(_np.ndarray):
    """An RGBA picture, (height, width, 4) uint8, that a notebook shows (_repr_png_)."""

    def _repr_png_(self):
        return _explora._png(_np.ascontiguousarray(self, dtype=_np.uint8))

    def png(self):
        """The picture as PNG bytes."""
        return self._repr_png_()


def render(db, trial, step=None, view="2d", width=960, height=600, style="default", gl="osmesa"):
    """One frame of a recorded trial (the last step when `step` is None): `view` "2d" is the map
    picture of `explora render` (Cairo), "3d" the off-screen 3D view (OSMesa, or gl="egl")."""
    pixels = _explora._render(str(db), str(trial), step, view, int(width), int(height), style, gl)
    return pixels.view(Image)


class DeliberativePlanner:
    """Base of an exploration strategy written in Python. explora's deliberative layer does the
    rest (frontier clusters, replanning every period, when the goal is reached or the path is
    blocked, the path to the goal, the controller); the strategy only chooses one robot's goal:

        class Nearest(explora.DeliberativePlanner):
            def choose_goal(self, view):
                costs = view.path_costs().ravel()
                reps = view.representatives
                if len(reps) == 0 or not np.isfinite(costs[reps]).any():
                    return None                       # no reachable target: the team is done
                best = min(reps, key=lambda c: (costs[c], c))
                return {"cell": int(best), "score": float(costs[best])}
        explora.register_strategy(Nearest, "nearest-py")

    choose_goal(view) gets an explora.PlanView (valid during the call) and returns None, a flat
    cell index, (cell, score) or {"cell", "score", "terms"}; the cell must be reachable. One
    instance serves one trial: __init__ receives the trial's configuration (a dict) and team
    size. An exception fails that trial with its traceback as the reason."""

    def __init__(self, config, robots):
        self.config = config
        self.robots = robots

    def choose_goal(self, view):
        raise NotImplementedError("a strategy implements choose_goal(view)")


def _source_hash(cls):
    """A digest of the strategy's source: its module's whole file when there is one (helpers
    outside the class count), else the class's own source or code."""
    parts = [cls.__module__, cls.__qualname__]
    try:
        parts.append(_inspect.getsource(_inspect.getmodule(cls)))
    except (OSError, TypeError):
        try:
            parts.append(_inspect.getsource(cls))
        except (OSError, TypeError):
            # no source (defined in a REPL): the bytecode and constants, nothing with an address
            for name, value in sorted(vars(cls).items()):
                code = getattr(value, "__code__", None) or getattr(getattr(value, "__func__", None), "__code__", None)
                if code:
                    parts.append(name + code.co_code.hex() + repr(code.co_consts))
                elif isinstance(value, (int, float, str, bytes, bool, tuple, type(None))):
                    parts.append(name + repr(value))
                else:
                    parts.append(name + type(value).__name__)
    return _hashlib.sha256("\n".join(parts).encode()).hexdigest()[:16]


def register_strategy(cls, name=None, description=None):
    """Registers a DeliberativePlanner subclass under `name` (default: cls.name, else the class
    name): run() and campaign() then take it like a built-in strategy. The digest of its source
    joins the trial id, so an edited strategy's trials are run again, not read back. The
    description (`explora list`) defaults to the first line of the class's own docstring.
    Returns cls."""
    if not (isinstance(cls, type) and issubclass(cls, DeliberativePlanner)):
        raise TypeError("register_strategy takes a subclass of explora.DeliberativePlanner")
    name = name or getattr(cls, "name", None) or cls.__name__
    own_doc = (cls.__doc__ or "").strip()  # not inherited: DeliberativePlanner's is not the strategy's
    description = description or own_doc.split("\n")[0] or "a strategy written in Python"
    _explora._register_strategy(name, description, cls, _source_hash(cls))
    return cls


PlanView = _explora.PlanView
