#include "anchored_submaps.h"

#include <algorithm>
#include <cmath>

namespace explora {

namespace {

constexpr double kScale = 1000.0;    // fixed-point log-odds units per unit
constexpr double kMinSpread = 0.5;   // m, anchors closer together than this fix no rotation
constexpr double kMinVariance = 1e-4;  // m^2, floor of an anchor's variance (its weight is the inverse)

}  // namespace

Rigid2 fit_rigid(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to, double min_spread,
                 const std::vector<double>& weights) {
  Rigid2 t;
  const std::size_t n = std::min(from.size(), to.size());
  auto weight = [&](std::size_t i) { return i < weights.size() ? weights[i] : 1.0; };
  double total = 0;
  Eigen::Vector2d pf = Eigen::Vector2d::Zero(), pt = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    total += weight(i);
    pf += weight(i) * from[i];
    pt += weight(i) * to[i];
  }
  if (!(total > 0.0)) return t;
  pf /= total;
  pt /= total;
  double sxx = 0, sxy = 0, spread = 0;  // cross terms of the centred pairs (2D Kabsch)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = from[i] - pf, b = to[i] - pt;
    sxx += weight(i) * a.dot(b);
    sxy += weight(i) * (a.x() * b.y() - a.y() * b.x());
    spread += weight(i) * a.squaredNorm();
  }
  if (std::sqrt(spread / total) >= min_spread && (sxx != 0.0 || sxy != 0.0)) {
    const double angle = std::atan2(sxy, sxx);
    t.c = std::cos(angle);
    t.s = std::sin(angle);
  }
  const Eigen::Vector2d rotated = t.apply(pf);  // no translation yet
  t.tx = pt.x() - rotated.x();
  t.ty = pt.y() - rotated.y();
  return t;
}

AnchoredSubmaps::AnchoredSubmaps(const OccupancyGrid& grid, int robots) : geometry_(grid.geometry()) {
  const GridConfig& c = grid.config();
  hit_ = static_cast<int>(std::lround(c.log_odds_hit * kScale));
  miss_ = static_cast<int>(std::lround(c.log_odds_miss * kScale));
  min_ = static_cast<int>(std::lround(std::max(c.log_odds_min, -30.0) * kScale));
  max_ = static_cast<int>(std::lround(std::min(c.log_odds_max, 30.0) * kScale));
  const auto cells = static_cast<std::size_t>(geometry_.size());
  open_.resize(static_cast<std::size_t>(robots));
  for (Open& o : open_) o.value.assign(cells, kUntouched);
  sum_.assign(cells, 0);
  cover_.assign(cells, 0);
  dirty_mark_.assign(cells, 0);
}

std::size_t AnchoredSubmaps::memory_bytes() const {
  std::size_t bytes = (sum_.capacity() + cover_.capacity()) * sizeof(std::int32_t) + dirty_mark_.capacity();
  for (const Open& o : open_) bytes += o.value.capacity() * sizeof(std::int16_t) + o.touched.capacity() * sizeof(int);
  for (const Closed& m : closed_)
    bytes += m.value.capacity() * sizeof(std::int16_t) + m.anchors.capacity() * sizeof(int) +
             m.anchored_at.capacity() * sizeof(Eigen::Vector2d) + m.weights.capacity() * sizeof(double);
  return bytes;
}

void AnchoredSubmaps::touch(int cell) {
  if (dirty_mark_[static_cast<std::size_t>(cell)]) return;
  dirty_mark_[static_cast<std::size_t>(cell)] = 1;
  dirty_.push_back(cell);
}

void AnchoredSubmaps::flush(OccupancyGrid& grid) {
  if (dirty_.empty()) return;
  assigned_.clear();
  for (const int cell : dirty_) {
    const auto c = static_cast<std::size_t>(cell);
    dirty_mark_[c] = 0;
    const int l = std::clamp(sum_[c], min_, max_);
    assigned_.push_back({cell, static_cast<float>(l / kScale), cover_[c] > 0});
  }
  dirty_.clear();
  grid.assign(assigned_);
}

void AnchoredSubmaps::add_scan(int robot, const std::vector<ScanCell>& cells, OccupancyGrid& grid) {
  Open& o = open_[static_cast<std::size_t>(robot)];
  for (const ScanCell& sc : cells) {
    const auto c = static_cast<std::size_t>(sc.index);
    const bool fresh = o.value[c] == kUntouched;
    const int before = fresh ? 0 : o.value[c];
    const int after = std::clamp(before + (sc.hit ? hit_ : miss_), min_, max_);
    if (fresh) {
      o.touched.push_back(sc.index);
      o.box.add(geometry_.cell_x(sc.index), geometry_.cell_y(sc.index));
      ++cover_[c];
    }
    o.value[c] = static_cast<std::int16_t>(after);
    sum_[c] += after - before;
    touch(sc.index);
  }
  flush(grid);
}

void AnchoredSubmaps::close(int robot) {
  Open& o = open_[static_cast<std::size_t>(robot)];
  Closed m;
  m.box = o.box;
  if (!m.box.empty()) {
    m.value.assign(static_cast<std::size_t>(m.box.area()), kUntouched);
    const int w = m.box.x1 - m.box.x0 + 1;
    for (const int cell : o.touched) {
      const int x = geometry_.cell_x(cell) - m.box.x0, y = geometry_.cell_y(cell) - m.box.y0;
      m.value[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          o.value[static_cast<std::size_t>(cell)];
      o.value[static_cast<std::size_t>(cell)] = kUntouched;
    }
    m.anchors = o.landmarks;
    m.anchored_at = o.landmark_at;
    m.weights = o.landmark_weight;
    // a submap no exported landmark anchors stays where it was drawn: nothing says it moved
    if (!m.anchors.empty()) closed_.push_back(std::move(m));
  }
  o.touched.clear();
  o.box = CellRect{};
  o.landmarks.clear();
  o.landmark_at.clear();
  o.landmark_weight.clear();
  o.travel = 0.0;
  o.turn = 0.0;
}

std::array<Eigen::Vector2d, 4> AnchoredSubmaps::corners(const CellRect& box) const {
  const double res = geometry_.resolution;
  const double x0 = geometry_.origin_x + box.x0 * res, x1 = geometry_.origin_x + (box.x1 + 1) * res;
  const double y0 = geometry_.origin_y + box.y0 * res, y1 = geometry_.origin_y + (box.y1 + 1) * res;
  return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x0, y1), Eigen::Vector2d(x1, y1)};
}

const LandmarkEstimate* AnchoredSubmaps::exported(int id, const TeamEstimate& estimate) const {
  if (id < 0 || id >= static_cast<int>(index_of_id_.size()) || index_of_id_[static_cast<std::size_t>(id)] < 0) return nullptr;
  return &estimate.landmarks[static_cast<std::size_t>(index_of_id_[static_cast<std::size_t>(id)])];
}

void AnchoredSubmaps::draw(const Closed& m, const Rigid2& t, int sign) {
  const int w = m.box.x1 - m.box.x0 + 1, h = m.box.y1 - m.box.y0 + 1;
  const double res = geometry_.resolution;
  // the box's corners where t takes them, as grid cells
  CellRect target;
  for (const Eigen::Vector2d& corner : corners(m.box)) {
    const Eigen::Vector2d q = t.apply(corner);
    target.add(geometry_.world_to_cell_x(q.x()), geometry_.world_to_cell_y(q.y()));
  }
  target.x0 = std::max(target.x0, 0);
  target.y0 = std::max(target.y0, 0);
  target.x1 = std::min(target.x1, geometry_.width - 1);
  target.y1 = std::min(target.y1, geometry_.height - 1);
  if (target.empty()) return;
  // every target cell takes the value of the submap cell its centre comes from (no holes under
  // a rotation, unlike pushing each submap cell forward)
  for (int gy = target.y0; gy <= target.y1; ++gy)
    for (int gx = target.x0; gx <= target.x1; ++gx) {
      const Eigen::Vector2d p = t.inverse({geometry_.origin_x + (gx + 0.5) * res, geometry_.origin_y + (gy + 0.5) * res});
      const int sx = static_cast<int>(std::floor((p.x() - geometry_.origin_x) / res)) - m.box.x0;
      const int sy = static_cast<int>(std::floor((p.y() - geometry_.origin_y) / res)) - m.box.y0;
      if (sx < 0 || sy < 0 || sx >= w || sy >= h) continue;
      const std::int16_t v = m.value[static_cast<std::size_t>(sy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(sx)];
      if (v == kUntouched) continue;
      const int cell = geometry_.index(gx, gy);
      sum_[static_cast<std::size_t>(cell)] += sign * v;
      cover_[static_cast<std::size_t>(cell)] += sign;
      touch(cell);
    }
}

Rigid2 AnchoredSubmaps::anchored_motion(const std::vector<int>& anchors, const std::vector<Eigen::Vector2d>& at,
                                        const std::vector<double>& weights, const TeamEstimate& estimate) {
  now_.clear();
  from_.clear();
  weights_.clear();
  for (std::size_t a = 0; a < anchors.size(); ++a) {
    const LandmarkEstimate* l = exported(anchors[a], estimate);
    if (!l) continue;
    now_.emplace_back(l->position.x(), l->position.y());
    from_.push_back(at[a]);
    weights_.push_back(weights[a]);
  }
  return fit_rigid(from_, now_, kMinSpread, weights_);
}

double AnchoredSubmaps::corner_shift(const CellRect& box, const Rigid2& a, const Rigid2& b) const {
  double shift = 0.0;
  for (const Eigen::Vector2d& p : corners(box)) shift = std::max(shift, (a.apply(p) - b.apply(p)).norm());
  return shift;
}

int AnchoredSubmaps::update(const TeamEstimate& estimate, OccupancyGrid& grid) {
  const GridConfig& config = grid.config();
  const double limit = 0.5 * geometry_.resolution;
  int max_id = -1;
  for (const LandmarkEstimate& l : estimate.landmarks) max_id = std::max(max_id, l.id);
  index_of_id_.assign(static_cast<std::size_t>(max_id + 1), -1);
  for (std::size_t i = 0; i < estimate.landmarks.size(); ++i)
    if (estimate.landmarks[i].id >= 0) index_of_id_[static_cast<std::size_t>(estimate.landmarks[i].id)] = static_cast<int>(i);

  for (std::size_t r = 0; r < open_.size(); ++r) {
    Open& o = open_[r];
    const Pose2& pose = estimate.poses[r];
    bool close_now = false;
    if (o.started) {
      o.travel += std::hypot(pose.x - o.last_pose.x, pose.y - o.last_pose.y);
      o.turn += std::abs(wrap_angle(pose.theta - o.last_pose.theta));
      close_now = o.travel >= config.submap_travel || o.turn >= config.submap_turn;
    }
    o.started = true;
    o.last_pose = pose;
    if (close_now) close(static_cast<int>(r));
    // this step's sightings anchor the submap this step's scan goes into
    if (r < estimate.observed_landmarks.size())
      for (const int id : estimate.observed_landmarks[r])
        if (exported(id, estimate) && std::find(o.landmarks.begin(), o.landmarks.end(), id) == o.landmarks.end()) o.landmarks.push_back(id);
    // its anchors where the estimate has them as this step's scan is drawn: the frame of its last scan
    o.landmark_at.clear();
    o.landmark_weight.clear();
    std::size_t kept = 0;
    for (const int id : o.landmarks) {
      const LandmarkEstimate* l = exported(id, estimate);
      if (!l) continue;  // no longer exported
      o.landmarks[kept++] = id;
      o.landmark_at.emplace_back(l->position.x(), l->position.y());
      o.landmark_weight.push_back(1.0 / (l->covariance(0, 0) + l->covariance(1, 1) + kMinVariance));
    }
    o.landmarks.resize(kept);
  }

  int moved = 0;
  for (Closed& m : closed_) {
    const Rigid2 t = anchored_motion(m.anchors, m.anchored_at, m.weights, estimate);
    if (corner_shift(m.box, t, m.drawn) < limit) continue;
    draw(m, m.drawn, -1);
    draw(m, t, +1);
    m.drawn = t;
    ++moved;
  }
  redraws_ += moved;
  flush(grid);
  return moved;
}

}  // namespace explora
