// The team's occupancy grid, built from laser scans at the ESTIMATED poses and shared by the team.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "explora/grid_geometry.h"
#include "explora/laser.h"
#include "explora/validator.h"

namespace explora {

struct GridConfig {
  double resolution = 0.1;  // m per cell; typically 0.1
  double margin = 1.0;      // m of grid beyond the scenario bounds; typically 1
  // "log-odds" (default) or "counting" (the original tool's reflection-probability model)
  std::string model = "log-odds";
  double log_odds_hit = 0.85;    // added to a cell at a beam end; typically 0.85
  double log_odds_miss = -0.4;   // added to a cell a beam crossed; typically -0.4
  double log_odds_min = -4.0;    // clamp; typically -4
  double log_odds_max = 4.0;     // clamp; typically 4
  double occupied_threshold = 0.0;  // log-odds above: occupied (below: free; exactly 0: unknown)
  int counting_horizon = 33;     // counting model: cap on a cell's count; typically 33
  bool bumper_contacts = true;   // a bumper's contact marks its cell occupied (the laser cannot clear it); typically true
  // bumper_contacts: where the team would end `done`, the contacts that the laser beneath them
  // reads free and that cut the robots off from free space seen beyond them go back to the laser
  // and the planner plans again (a contact drawn at a drifted pose can seal a door the laser sees
  // open); they are marked again if that finds nothing; typically true
  bool release_contacts = true;
  // release_contacts: the least free space seen beyond the marks, with a frontier, that they cut
  // the robots off from, as a share of the free space the robots reach; typically 0.2
  double release_min_share = 0.2;
  // "landmarks": each robot's scans are kept in submaps anchored to the landmarks it observed
  // meanwhile, and a submap moves when the SLAM estimate of its landmarks moves (a loop closure
  // redraws the grid it drew), where the back end says what each robot observed (ekf) and the
  // model is log-odds (the true pose, pf and the counting model keep the plain grid); "none": a
  // scan stays where it was drawn; typically none (docs/slam.md: why not yet the default)
  std::string anchoring = "none";
  double submap_travel = 2.0;    // m, a robot's estimated travel after which its submap closes; typically 2
  double submap_turn = 1.0;      // rad, a robot's estimated turning that closes its submap; typically 1
  // with anchoring: the grid that the path follower, the footprint guard and the behaviours'
  // avoid-obstacles read. "plain": a second grid whose scans stay where they were drawn, as the
  // robot's own recent scans agree with its estimated pose; "anchored": the planner's (moved
  // submaps put walls where the robot's estimate and its last scans do not); typically plain
  std::string control_grid = "plain";
  // control_grid plain: its log-odds clamp on either side, so that the robot's last few scans
  // overrule what older passes drew there at another drift (1.2: two hits or three misses turn a
  // cell); typically 1.2
  double control_clamp = 1.2;
  // control_grid plain: what the planner's grid takes from it. "none": the anchored grid alone;
  // "kept": also every cell a scan hit while the control grid showed it occupied, until the
  // control grid's scans clear it (old submaps drawn at other drifts outvote thin walls and
  // clutter that the laser sees now); "recent": only those hit within control_obstacle_time;
  // typically kept
  std::string control_obstacles = "kept";
  double control_obstacle_time = 60.0;  // s, control_obstacles recent: how long a hit stays an obstacle; typically 60

  template <class V> void visit(V& v) {
    v.field("resolution", resolution, "m", "cell size");
    v.field("margin", margin, "m", "grid beyond the scenario bounds");
    v.field("model", model, "", "log-odds or counting (original tool)");
    v.field("log_odds_hit", log_odds_hit, "1", "log-odds added at a beam end");
    v.field("log_odds_miss", log_odds_miss, "1", "log-odds added along a beam");
    v.field("log_odds_min", log_odds_min, "1", "lower clamp");
    v.field("log_odds_max", log_odds_max, "1", "upper clamp");
    v.field("occupied_threshold", occupied_threshold, "1", "log-odds above which a cell is occupied");
    v.field("counting_horizon", counting_horizon, "count", "counting model: cap on a cell's count");
    v.field("bumper_contacts", bumper_contacts, "1",
            "a bumper's contact point marks its cell occupied, whatever the laser says; false = the laser alone builds the grid");
    v.field("release_contacts", release_contacts, "1",
            "bumper_contacts: before the team ends done, contacts the laser reads free that cut the robots off from "
            "free space seen beyond them go back to the laser and the planner plans again (marked again if that finds nothing)");
    v.field("release_min_share", release_min_share, "1",
            "release_contacts: the least free space seen beyond the marks, with a frontier, that they cut the robots off "
            "from, as a share of the free space the robots reach");
    v.field("anchoring", anchoring, "",
            "landmarks: scans kept in per-robot submaps that follow the estimate of the landmarks seen with them "
            "(ekf, log-odds; the true pose, pf and the counting model keep the plain grid); none: scans stay where they were drawn");
    v.field("submap_travel", submap_travel, "m", "anchoring: a robot's estimated travel that closes its submap");
    v.field("submap_turn", submap_turn, "rad", "anchoring: a robot's estimated turning that closes its submap");
    v.field("control_grid", control_grid, "",
            "anchoring: the grid the controller, footprint guard and avoid-obstacles read: plain (a second grid, scans "
            "where they were drawn) or anchored (the planner's)");
    v.field("control_clamp", control_clamp, "1",
            "control_grid plain: its log-odds clamp on either side, so that the last few scans overrule older passes");
    v.field("control_obstacles", control_obstacles, "",
            "control_grid plain: the planner's grid is the anchored one plus the control grid's cells hit while occupied: "
            "kept (until its scans clear them), recent (for control_obstacle_time) or none");
    v.field("control_obstacle_time", control_obstacle_time, "s",
            "control_obstacles recent: how long a hit stays an obstacle to the planner");
  }
  void validate(Validator& check) const;
  /// Whether the model lets scans be kept in anchored submaps (anchoring "landmarks", log-odds:
  /// counts do not move); the back end must also say what each robot observed.
  bool anchors_submaps() const { return anchoring == "landmarks" && model == "log-odds"; }
  /// The controller's plain grid (control_grid "plain"): this model with its clamps at most
  /// control_clamp either side of 0, so that the last few scans decide.
  GridConfig control_grid_config() const;
  /// Whether the planner reads a grid of its own (planning_grid.h): anchored submaps, the plain
  /// control grid and control_obstacles other than "none".
  bool plans_with_control_obstacles() const {
    return anchors_submaps() && control_grid == "plain" && control_obstacles != "none";
  }
};

/// An inclusive rectangle of cells, [x0, x1] x [y0, y1]; empty when x0 > x1.
struct CellRect {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x0 > x1 || y0 > y1; }
  long area() const { return empty() ? 0 : static_cast<long>(x1 - x0 + 1) * (y1 - y0 + 1); }
  void add(int x, int y) {
    if (empty()) { x0 = x1 = x; y0 = y1 = y; return; }
    x0 = x < x0 ? x : x0; x1 = x > x1 ? x : x1;
    y0 = y < y0 ? y : y0; y1 = y > y1 ? y : y1;
  }
  bool operator==(const CellRect&) const = default;
};

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };
/// The raw values of CellState as the grid's state array holds them, for loops over that array.
inline constexpr std::uint8_t kUnknownCell = static_cast<std::uint8_t>(CellState::kUnknown);
inline constexpr std::uint8_t kFreeCell = static_cast<std::uint8_t>(CellState::kFree);
inline constexpr std::uint8_t kOccupiedCell = static_cast<std::uint8_t>(CellState::kOccupied);

/// A cell's log-odds set outright (OccupancyGrid::assign); `known` false makes it unknown again.
struct AssignedCell {
  int index = 0;
  float log_odds = 0.0f;
  bool known = true;
};

/// A cell one scan updates: crossed by a beam (a miss) or at the end of a beam with an echo (a
/// hit, which wins over the misses of the same scan).
struct ScanCell {
  int index = 0;
  bool hit = false;
};

class OccupancyGrid;

/// Finds the cells a scan updates, apart from the grid's contents: the expensive half of
/// OccupancyGrid::integrate, so that the robots' scans of a step can be traced at once, on several
/// threads (one tracer each), and applied in robot order with the same result as one by one.
class ScanTracer {
 public:
  /// The cells of `scan` (at scan.sensor_pose) on `grid`, each once, in the order the beams first
  /// reach them (replaces `out`). Reads only the grid's geometry and model, never its cells.
  void trace(const OccupancyGrid& grid, const LaserScan& scan, const LaserConfig& laser, std::vector<ScanCell>& out);

 private:
  std::vector<std::uint8_t> touched_;  // per grid cell, while tracing: not, missed, hit (all "not" between traces)
  std::vector<int> touched_list_;
};

class OccupancyGrid {
 public:
  OccupancyGrid(const GridGeometry& geometry, const GridConfig& config);

  const GridGeometry& geometry() const { return geometry_; }
  const GridConfig& config() const { return config_; }
  /// Integrates one scan taken at scan.sensor_pose: cells along each beam become freer, the end
  /// cell of a beam that hit becomes more occupied. The same as apply(the tracer's cells).
  void integrate(const LaserScan& scan, const LaserConfig& laser);
  /// Integrates the cells of one scan that a ScanTracer found on a grid of this geometry and model.
  void apply(const std::vector<ScanCell>& cells);

  CellState state(int index) const { return static_cast<CellState>(state_[index]); }
  const std::vector<std::uint8_t>& states() const { return state_; }  ///< CellState per cell
  /// Occupancy in percent: 0 free .. 100 occupied, exactly 50 unknown (the original tool's value).
  std::uint8_t percent(int index) const { return percent_[index]; }
  const std::vector<std::uint8_t>& percents() const { return percent_; }
  /// Cells whose state changed since the last call (for incremental consumers); clears the list.
  std::vector<int> take_changed();
  int known_cells() const { return known_cells_; }
  /// A stamp of the grid's contents: it changes with every change of a cell's state or percent,
  /// and no two states of any grids share one (stamps come from one process-wide counter), so a
  /// consumer that kept the stamp of what it derived knows whether that is still this grid's. A
  /// copy keeps the stamp: it holds the same cells.
  std::uint64_t stamp() const { return stamp_; }
  /// The rectangles holding every cell whose state or percent changed since the grid's contents
  /// had `since` (appended to `out`); false when the grid does not remember that far back (or
  /// never had that stamp), so the consumer must derive everything again.
  bool changes_since(std::uint64_t since, std::vector<CellRect>& out) const;
  /// Sets cells' log-odds outright, clamped (log-odds model only; touched cells keep theirs): how
  /// a grid that is the sum of moving submaps writes what it computed. One change of the stamp.
  void assign(const std::vector<AssignedCell>& cells);
  /// Copies the cells of `rects` from `source` (the same geometry and model), bumper contacts
  /// included, except where skip[cell] != 0 (one byte per cell): how a grid kept beside another
  /// follows it. One change of the stamp.
  void copy_cells(const OccupancyGrid& source, const std::vector<CellRect>& rects, const std::vector<std::uint8_t>& skip);
  /// Forces one cell to a state, as if fully observed (free: log-odds min / no hits; occupied:
  /// log-odds max / all hits; unknown: never observed). For hand-made maps in tests and tools.
  void set_state(int index, CellState state);
  /// A bumper touched a wall in this cell: occupied from now on, whatever the laser says later.
  /// Walls thinner than a cell (the 5 cm specks of clutter in real maps) let most beams pass
  /// through their cell and read free to the laser; without this a robot would drive into one for
  /// ever. The laser's evidence goes on beneath the mark (from the strongest occupied one: at the
  /// default log-odds about ten misses read free, and a hit undoes two), for release_contacts(). A cell
  /// released once and touched again is marked for good. Returns false when the cell was already
  /// marked.
  bool mark_contact(int index);
  bool is_contact(int index) const {
    return !contact_.empty() && (contact_[static_cast<std::size_t>(index)] & kContactMarked) != 0;
  }
  /// The marked cells, never released, whose laser evidence beneath the mark reads free, in
  /// increasing order: the marks the laser disputes. A contact drawn at a drifted pose can stand
  /// in a doorway the laser sees open, and seal a room (docs/strategies.md).
  std::vector<int> contacts_read_free() const;
  /// Hands those cells (of contacts_read_free()) back to the laser: each reads what its evidence
  /// says, and a later contact there marks it for good. One change of the stamp.
  void release_contacts(const std::vector<int>& cells);
  /// Marks released cells as contacts again (never released since), as they were before
  /// release_contacts(). One change of the stamp.
  void restore_contacts(const std::vector<int>& cells);

 private:
  friend class ScanTracer;  // reads the model (occ_count_) and geometry, never the cells
  void update_cell(int index, bool hit);
  // the cell reads what its evidence (log-odds or counts) says
  void store_evidence(int index);
  // the log-odds model's cell set to l (clamped, known) or to unknown; notes what changed
  void set_log_odds(int index, float l, bool known);
  // the cell now reads `next` with `pct` (a known cell's kept off 50, on its state's side): the
  // pending change rectangle, the percent and the state
  void store_cell(int index, CellState next, std::uint8_t pct);
  // the cell's state becomes `next`: the known count and the changed list follow
  void change_state(int index, CellState next);
  /// Closes one modification: a new stamp, and the rectangle of what changed in the log.
  void record_change(const CellRect& changed);
  std::uint8_t log_odds_percent(float l) const;  // round(100 p), exact, via percent_lut_

  GridGeometry geometry_;
  GridConfig config_;
  std::vector<float> log_odds_;          // log-odds model
  std::vector<std::uint8_t> occ_count_;  // counting model
  std::vector<std::uint8_t> total_count_;
  std::vector<std::uint8_t> state_;
  // per cell, bits: kContactMarked (a bumper's mark), kContactReleased (released once); empty
  // until the first contact
  std::vector<std::uint8_t> contact_;
  static constexpr std::uint8_t kContactMarked = 1, kContactReleased = 2;
  std::vector<std::uint8_t> percent_;
  ScanTracer tracer_;                    // integrate()'s
  std::vector<ScanCell> scan_cells_;     // integrate()'s
  std::vector<int> changed_;
  std::vector<std::uint8_t> changed_mark_;  // cell already listed in changed_
  // log-odds model: percent at both edges of each bin of width 1/kLutScale over [min, max]; a
  // bin whose edges agree needs no exp()
  std::vector<std::uint8_t> percent_lut_lo_;
  std::vector<std::uint8_t> percent_lut_hi_;
  int known_cells_ = 0;
  // the change log: stamp_ is the contents now; log_[i] the change that led to log_stamps_[i],
  // oldest first, after the contents of log_base_
  std::uint64_t stamp_ = 0;
  std::uint64_t log_base_ = 0;
  std::vector<std::uint64_t> log_stamps_;
  std::vector<CellRect> log_;
  CellRect pending_;  // cells changed by the scan being integrated
};

}  // namespace explora
