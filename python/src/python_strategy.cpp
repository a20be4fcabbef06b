// Strategies written in Python: a registered class is instantiated once per trial and asked for
// one robot's goal at each replanning (DeliberativePlanner::choose_goal), through a view of the
// team's grid, frontier clusters, path costs, poses and covariances as numpy arrays.
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "columns.h"
#include "explora/config.h"
#include "explora/deliberative_planner.h"
#include "module.h"

namespace explora::python {
namespace {

// What one choose_goal call sees. It points into the planner's context, so it is valid only
// during that call; a view kept and used later raises instead of reading freed memory.
class PlanView {
 public:
  PlanView(const TeamView& view, int robot, int robot_cell, const std::vector<FrontierCluster>& clusters,
           CostMap& cost_map, const PathCostConfig& path_cost)
      : view_(view), robot_(robot), robot_cell_(robot_cell), clusters_(clusters), cost_map_(cost_map),
        path_cost_(path_cost) {}

  void invalidate() { valid_ = false; }
  bool computed() const { return computed_; }
  void compute() {
    cost_map_.compute(*view_.grid, robot_cell_, path_cost_);
    computed_ = true;
  }

  int step() const { return check().view_.step; }
  double time() const { return check().view_.time; }
  int robot() const { return check().robot_; }
  int robot_cell() const { return check().robot_cell_; }
  int robots() const { return static_cast<int>(check().view_.estimate->poses.size()); }
  const GridGeometry& geometry() const { return check().view_.grid->geometry(); }

  py::array_t<std::uint8_t> grid() const {
    const GridGeometry& g = geometry();
    py::array_t<std::uint8_t> out({g.height, g.width});
    const auto& states = view_.grid->states();
    std::copy(states.begin(), states.end(), out.mutable_data());
    return out;
  }
  py::list clusters() const {
    check();
    py::list out;
    for (const FrontierCluster& c : clusters_)
      out.append(py::array_t<std::int64_t>(static_cast<py::ssize_t>(c.cells.size()),
                                           std::vector<std::int64_t>(c.cells.begin(), c.cells.end()).data()));
    return out;
  }
  py::array_t<std::int64_t> representatives() const {
    check();
    std::vector<std::int64_t> r;
    for (const FrontierCluster& c : clusters_) r.push_back(c.representative);
    return py::array_t<std::int64_t>(static_cast<py::ssize_t>(r.size()), r.data());
  }
  py::array_t<double> poses() const {
    const auto& p = check().view_.estimate->poses;
    py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{3}});
    auto w = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto r = static_cast<py::ssize_t>(i);
      w(r, 0) = p[i].x;
      w(r, 1) = p[i].y;
      w(r, 2) = p[i].theta;
    }
    return out;
  }
  py::array_t<double> covariances() const {
    const auto& c = check().view_.estimate->pose_covariances;
    py::array_t<double> out({static_cast<py::ssize_t>(c.size()), py::ssize_t{3}, py::ssize_t{3}});
    auto w = out.mutable_unchecked<3>();
    for (std::size_t i = 0; i < c.size(); ++i)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) w(static_cast<py::ssize_t>(i), a, b) = c[i](a, b);
    return out;
  }
  // Dijkstra costs (m, with the configured penalties) from the robot's cell to every cell, as a
  // (height, width) array; inf where unreachable. Computed once per call of choose_goal.
  py::array_t<double> path_costs() {
    check();
    if (!computed_) compute();
    const GridGeometry& g = geometry();
    py::array_t<double> out({g.height, g.width});
    double* d = out.mutable_data();
    for (int i = 0; i < g.size(); ++i) d[i] = cost_map_.cost(i);
    return out;
  }
  py::array_t<std::int64_t> path_to(int cell) {
    check_cell(cell);
    if (!computed_) compute();
    const std::vector<int> p = cost_map_.path_to(cell);
    return py::array_t<std::int64_t>(static_cast<py::ssize_t>(p.size()), std::vector<std::int64_t>(p.begin(), p.end()).data());
  }
  py::tuple cell_center(int cell) const {
    check_cell(cell);
    const Eigen::Vector2d c = geometry().cell_center(cell);
    return py::make_tuple(c.x(), c.y());
  }
  int cell_at(double x, double y) const { return geometry().index_at(x, y); }

 private:
  const PlanView& check() const {
    if (!valid_) throw std::runtime_error("this view of the team belongs to a finished choose_goal call; keep values, not the view");
    return *this;
  }
  void check_cell(int cell) const {
    if (cell < 0 || cell >= geometry().size())
      throw std::out_of_range("cell " + std::to_string(cell) + " is outside the grid (0 .. " + std::to_string(geometry().size() - 1) + ")");
  }
  const TeamView& view_;
  int robot_;
  int robot_cell_;
  const std::vector<FrontierCluster>& clusters_;
  CostMap& cost_map_;
  const PathCostConfig& path_cost_;
  bool valid_ = true;
  bool computed_ = false;
};

// a Python exception with its traceback, as the text a failed trial records as its reason
std::string describe(py::error_already_set& e) {
  try {
    const py::object lines = py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
    return py::str("").attr("join")(lines).cast<std::string>();
  } catch (...) {
    return e.what();
  }
}

class PythonPlanner final : public DeliberativePlanner {
 public:
  PythonPlanner(const TrialConfig& config, PyObject* cls, std::string name, std::string source_hash)
      : DeliberativePlanner(config), name_(std::move(name)), source_hash_(std::move(source_hash)) {
    py::gil_scoped_acquire gil;
    try {
      py::dict json_config = to_python(nlohmann::json::parse(config_to_json(config).dump()));
      instance_ = py::reinterpret_borrow<py::object>(cls)(json_config, config.robots);
    } catch (py::error_already_set& e) {
      throw std::runtime_error("strategy '" + name_ + "' (Python) could not be created:\n" + describe(e));
    }
  }
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    instance_ = py::object();
  }

 protected:
  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    py::gil_scoped_acquire gil;
    if (!announced_) {
      announced_ = true;
      ctx.events.push_back(make_event(ctx.view.step, -1, "STRATEGY_SOURCE",
                            {{"strategy", name_}, {"language", "python"}, {"source_hash", source_hash_}}));
    }
    // shared with Python, which may keep it: once invalidated it reads nothing of the context
    const auto view = std::make_shared<PlanView>(ctx.view, ctx.robot, ctx.robot_cell, ctx.clusters, ctx.cost_map,
                                                 config().planner.path_cost);
    try {
      const py::object answer = instance_.attr("choose_goal")(view);
      view->invalidate();
      return parse(answer, *view, ctx);
    } catch (py::error_already_set& e) {
      view->invalidate();
      throw std::runtime_error("strategy '" + name_ + "' (Python) raised:\n" + describe(e));
    }
  }

 private:
  std::optional<Choice> parse(const py::object& answer, PlanView& view, PlanContext& ctx) {
    if (answer.is_none()) return std::nullopt;
    Choice choice;
    if (py::isinstance<py::dict>(answer)) {
      const py::dict d = answer;
      if (!d.contains("cell")) throw std::runtime_error("strategy '" + name_ + "': choose_goal returned a dict without 'cell'");
      choice.goal_cell = d["cell"].cast<int>();
      if (d.contains("score")) choice.score = d["score"].cast<double>();
      if (d.contains("terms"))
        choice.terms = nlohmann::json::parse(py::module_::import("json").attr("dumps")(d["terms"]).cast<std::string>());
    } else if (py::isinstance<py::tuple>(answer)) {
      const py::tuple t = answer;
      if (t.size() < 1) throw std::runtime_error("strategy '" + name_ + "': choose_goal returned an empty tuple");
      choice.goal_cell = t[0].cast<int>();
      if (t.size() > 1) choice.score = t[1].cast<double>();
    } else {
      try {
        choice.goal_cell = answer.cast<int>();
      } catch (const py::cast_error&) {
        throw std::runtime_error("strategy '" + name_ + "': choose_goal must return None, a cell index, (cell, score) or "
                                 "{'cell': ..., 'score': ..., 'terms': {...}}, not " +
                                 py::repr(answer).cast<std::string>());
      }
    }
    const int cells = ctx.view.grid->geometry().size();
    if (choice.goal_cell < 0 || choice.goal_cell >= cells)
      throw std::runtime_error("strategy '" + name_ + "': goal cell " + std::to_string(choice.goal_cell) +
                               " is outside the grid (0 .. " + std::to_string(cells - 1) + ")");
    // the deliberative layer plans the path through ctx.cost_map: it must be the robot's
    if (!view.computed()) view.compute();
    if (!ctx.cost_map.reachable(choice.goal_cell))
      throw std::runtime_error("strategy '" + name_ + "': goal cell " + std::to_string(choice.goal_cell) +
                               " is not reachable from robot " + std::to_string(ctx.robot) + "'s cell");
    return choice;
  }

  std::string name_;
  std::string source_hash_;
  py::object instance_;
  bool announced_ = false;
};

void register_strategy(const std::string& name, const std::string& description, const py::object& cls,
                       const std::string& source_hash) {
  if (name.empty()) throw std::invalid_argument("a strategy needs a name");
  // one reference kept for the life of the process: the registry outlives the interpreter's own
  // teardown, where releasing it would be unsafe
  PyObject* kept = cls.ptr();
  Py_INCREF(kept);
  register_planner({name, description + " (Python)",
                    [kept, name, source_hash](const TrialConfig& config) -> std::unique_ptr<Planner> {
                      return std::make_unique<PythonPlanner>(config, kept, name, source_hash);
                    },
                    source_hash});
}

}  // namespace

void bind_strategy(py::module_& m) {
  py::class_<PlanView, std::shared_ptr<PlanView>>(m, "PlanView", "what a Python strategy sees when one robot replans (valid during the call)")
      .def_property_readonly("step", &PlanView::step)
      .def_property_readonly("time", &PlanView::time, "s, simulated")
      .def_property_readonly("robot", &PlanView::robot, "the robot that replans")
      .def_property_readonly("robot_cell", &PlanView::robot_cell, "its cell (flat index)")
      .def_property_readonly("robots", &PlanView::robots)
      .def_property_readonly("width", [](const PlanView& v) { return v.geometry().width; })
      .def_property_readonly("height", [](const PlanView& v) { return v.geometry().height; })
      .def_property_readonly("resolution", [](const PlanView& v) { return v.geometry().resolution; }, "m per cell")
      .def_property_readonly("origin", [](const PlanView& v) { return py::make_tuple(v.geometry().origin_x, v.geometry().origin_y); })
      .def_property_readonly("grid", &PlanView::grid, "(height, width) uint8: 0 unknown, 1 free, 2 occupied")
      .def_property_readonly("clusters", &PlanView::clusters, "frontier clusters, each an array of flat cell indices")
      .def_property_readonly("representatives", &PlanView::representatives, "each cluster's goal cell")
      .def_property_readonly("poses", &PlanView::poses, "(robots, 3): estimated x, y, theta")
      .def_property_readonly("covariances", &PlanView::covariances, "(robots, 3, 3): pose covariances")
      .def("path_costs", &PlanView::path_costs, "(height, width) path costs from the robot's cell, inf if unreachable")
      .def("path_to", &PlanView::path_to, py::arg("cell"), "cells from the robot to `cell`")
      .def("cell_center", &PlanView::cell_center, py::arg("cell"), "(x, y) in m")
      .def("cell_at", &PlanView::cell_at, py::arg("x"), py::arg("y"), "flat index, -1 outside the grid");
  m.def("_register_strategy", &register_strategy, py::arg("name"), py::arg("description"), py::arg("cls"),
        py::arg("source_hash"));
}

}  // namespace explora::python
