// explora.open(db): a recorded database read through the store's own readers into pandas
// DataFrames and numpy arrays (no SQL here; docs/schema.md describes the tables they come from).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <mutex>

#include "columns.h"
#include "explora/error.h"
#include "explora/store.h"
#include "module.h"

namespace explora::python {
namespace {

// the metrics of TrialMetrics::visit (the one field list) under their stored names; a metric the
// stored JSON does not hold (an older build, a trial still running) stays absent: NaN or None
struct MetricColumns {
  Columns& out;
  const nlohmann::json& stored;
  template <class T> void field(const char* key, const T& /*shape*/) {
    const auto it = stored.find(key);
    const bool absent = it == stored.end() || it->is_null();
    if constexpr (std::is_same_v<T, double>) {
      out.set(key, absent ? std::numeric_limits<double>::quiet_NaN() : it->template get<double>());
    } else if constexpr (std::is_integral_v<T>) {
      if (!absent) out.set(key, it->template get<std::int64_t>());
    } else {
      out.set(key, absent ? py::object(py::none()) : to_python(*it));
    }
  }
};

std::vector<std::string> trial_ids(const py::object& ids) {
  if (py::isinstance<py::str>(ids)) return {ids.cast<std::string>()};
  return ids.cast<std::vector<std::string>>();
}

class Database {
 public:
  explicit Database(const std::string& path) : store_(Store::open(path, OpenMode::kReadOnly)) {}

  std::string path() const { return store_->path(); }

  py::object trials() const {
    const std::vector<StoredTrial> stored = without_gil([&] { return store_->trials(); });
    Columns c;
    for (const StoredTrial& t : stored) {
      c.next_row();
      c.set("trial_id", t.trial_id);
      c.set("scenario", t.scenario_name);
      c.set("scenario_hash", t.scenario_hash);
      c.set("planner", t.planner);
      c.set("slam", t.slam);
      c.set("robots", t.robots);
      c.set("seed", static_cast<std::int64_t>(t.seed));
      c.set("status", t.status);
      c.set("termination", t.termination);
      c.set("reason", t.reason);
      c.set("code_version", t.code_version);
      c.set("started_at", t.started_at);
      c.set("finished_at", t.finished_at);
      const nlohmann::json stored = nlohmann::json::parse(t.metrics_json.empty() ? "{}" : t.metrics_json);
      MetricColumns metrics{c, stored};
      const TrialMetrics shape{};  // only the field list and types: the values come from `stored`
      shape.visit(metrics);
      c.set("steps", t.steps);  // the column, also for a trial still running
      nlohmann::json config = nlohmann::json::parse(t.config_json.empty() ? "{}" : t.config_json);
      c.set_flattened("config", config);
    }
    return c.to_dataframe();
  }

  py::object team_steps(const py::object& ids) const {
    Columns c;
    for (const std::string& id : trial_ids(ids)) {
      require(id);
      const std::vector<StoredTeamStep> rows = without_gil([&] { return store_->team_steps(id); });
      for (const StoredTeamStep& s : rows) {
        const TeamStepRecord& r = s.record;
        c.next_row();
        c.set("trial_id", id);
        c.set("step", r.step);
        c.set("time", r.time);
        c.set("explored_fraction", r.explored_fraction);
        c.set("frontier_cells", r.frontier_cells);
        c.set("known_cells", r.known_cells);
        c.set("landmarks_mapped", r.landmarks_mapped);
        c.set("matched", r.slam.matched);
        c.set("new_landmarks", r.slam.new_landmarks);
        c.set("rejected", r.slam.rejected);
        c.set("nis", r.slam.nis);
        c.set("nis_dof", r.slam.nis_dof);
        c.set("assoc_true", r.slam.true_matches);
        c.set("assoc_false", r.slam.false_matches);
        c.set("assoc_missed", r.slam.missed_matches);
        c.set("assoc_duplicates", r.slam.duplicates);
        c.set("assoc_rejected_full", r.slam.capacity_rejected);
        c.set("nees", r.nees);
        c.set("nees_dof", r.nees_dof);
      }
    }
    return c.to_dataframe();
  }

  py::object robot_steps(const py::object& ids) const {
    Columns c;
    for (const std::string& id : trial_ids(ids)) {
      require(id);
      const std::vector<StoredRobotStep> rows = without_gil([&] { return store_->robot_steps(id); });
      for (const StoredRobotStep& s : rows) {
        const RobotStepRecord& r = s.record;
        c.next_row();
        c.set("trial_id", id);
        c.set("step", s.step);
        c.set("robot", s.robot);
        c.set("true_x", r.true_pose.x);
        c.set("true_y", r.true_pose.y);
        c.set("true_theta", r.true_pose.theta);
        c.set("est_x", r.estimated_pose.x);
        c.set("est_y", r.estimated_pose.y);
        c.set("est_theta", r.estimated_pose.theta);
        static const char* kAxes = "xyt";
        for (int i = 0; i < 3; ++i)
          for (int j = i; j < 3; ++j) c.set(std::string("cov_") + kAxes[i] + kAxes[j], r.pose_covariance(i, j));
        c.set("v", r.command.v);
        c.set("w", r.command.w);
        c.set("has_goal", r.has_goal);
        c.set("goal_x", r.goal.x());
        c.set("goal_y", r.goal.y());
        c.set("laser_hits", r.laser_hits);
        c.set("observations", r.observations);
        c.set("collided", r.collided);
        c.set("behaviour", r.behaviour);
      }
    }
    return c.to_dataframe();
  }

  py::object events(const py::object& ids) const {
    Columns c;
    for (const std::string& id : trial_ids(ids)) {
      require(id);
      const std::vector<StoredEvent> rows = without_gil([&] { return store_->events(id); });
      for (const StoredEvent& e : rows) {
        c.next_row();
        c.set("trial_id", id);
        c.set("step", e.step);
        c.set("robot", e.robot);
        c.set("type", e.type);
        c.set("data", to_python(nlohmann::json::parse(e.data_json.empty() ? "{}" : e.data_json)));
      }
    }
    return c.to_dataframe();
  }

  py::object landmarks(const std::string& id) const {
    require(id);
    const std::vector<LandmarkEstimate> rows = without_gil([&] { return store_->landmarks(id); });
    Columns c;
    for (const LandmarkEstimate& l : rows) {
      c.next_row();
      c.set("landmark_id", l.id);
      c.set("true_id", l.true_id);
      c.set("x", l.position.x());
      c.set("y", l.position.y());
      c.set("z", l.position.z());
      static const char* kAxes = "xyz";
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) c.set(std::string("cov_") + kAxes[i] + kAxes[j], l.covariance(i, j));
    }
    return c.to_dataframe();
  }

  // the latest snapshot at or before `step` (the last one when step is None)
  py::dict grid(const std::string& id, std::optional<int> step) const {
    require(id);
    const std::vector<StoredGrid> grids = without_gil([&] { return store_->grids(id); });
    if (grids.empty()) throw InputError({store_->path(), 0, 0}, "trial", id, "has no grid snapshot");
    const StoredGrid* chosen = nullptr;
    for (const StoredGrid& g : grids)
      if (!step || g.step <= *step) chosen = &g;
    if (!chosen)
      throw InputError({store_->path(), 0, 0}, "step", std::to_string(*step),
                       "is before the first grid snapshot of trial " + id + " (step " + std::to_string(grids.front().step) + ")");
    const GridGeometry& g = chosen->geometry;
    py::array_t<std::uint8_t> cells({g.height, g.width});
    std::copy(chosen->states.begin(), chosen->states.end(), cells.mutable_data());
    py::dict out;
    out["cells"] = cells;
    out["step"] = chosen->step;
    out["origin"] = py::make_tuple(g.origin_x, g.origin_y);
    out["resolution"] = g.resolution;
    out["snapshot_steps"] = [&] {
      std::vector<int> s;
      for (const StoredGrid& x : grids) s.push_back(x.step);
      return s;
    }();
    return out;
  }

 private:
  // one read of the store with the GIL released, so that other Python threads run meanwhile
  template <class Read> auto without_gil(const Read& read) const -> decltype(read()) {
    py::gil_scoped_release release;
    const std::lock_guard lock(mutex_);
    return read();
  }
  void require(const std::string& id) const {
    const std::lock_guard lock(mutex_);
    if (!store_->trial(id)) throw InputError({store_->path(), 0, 0}, "trial_id", id, "no such trial in the store");
  }
  std::unique_ptr<Store> store_;
  mutable std::mutex mutex_;  // a Store serves one thread at a time; Python threads may share this
};

}  // namespace

void bind_database(py::module_& m) {
  py::class_<Database>(m, "_Database")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &Database::path)
      .def("trials", &Database::trials)
      .def("team_steps", &Database::team_steps, py::arg("ids"))
      .def("robot_steps", &Database::robot_steps, py::arg("ids"))
      .def("events", &Database::events, py::arg("ids"))
      .def("landmarks", &Database::landmarks, py::arg("trial_id"))
      .def("grid", &Database::grid, py::arg("trial_id"), py::arg("step") = py::none());
}

}  // namespace explora::python
