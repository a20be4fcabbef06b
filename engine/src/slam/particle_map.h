// The landmark map of one particle (reference 4.3): one small EKF (mean and D x D covariance) per
// landmark, stored in fixed-size blocks that particles share copy-on-write. Copying a map copies
// only its block pointers (M / kBlock of them), so resampling never deep-copies a map; the first
// write to a shared block clones that one block. Each block keeps the bounding box of its means
// and its largest covariance trace, so a search for the landmarks near a point skips whole
// blocks (landmarks are appended in the order they are discovered, so a block's landmarks tend
// to lie close together).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cassert>
#include <cstddef>
#include <memory>
#include <vector>

namespace explora {

template <int D> struct MapLandmark {
  Eigen::Matrix<double, D, 1> mean = Eigen::Matrix<double, D, 1>::Zero();
  Eigen::Matrix<double, D, D> covariance = Eigen::Matrix<double, D, D>::Zero();
  int true_id = -1;  // id of the observation that created it (known association and metrics)
};

template <int D> class ParticleMap {
 public:
  static constexpr int kBlock = 16;  // landmarks per shared block
  using Landmark = MapLandmark<D>;
  using Vector = Eigen::Matrix<double, D, 1>;

  struct Block {
    std::array<Landmark, kBlock> items;
    int size = 0;
    Vector lo = Vector::Zero(), hi = Vector::Zero();  // bounding box of the means
    double max_trace = 0.0;                           // largest covariance trace in the block
  };

  int size() const { return size_; }
  int blocks() const { return static_cast<int>(blocks_.size()); }
  const Block& block(int b) const { return *blocks_[b]; }
  const Landmark& operator[](int i) const { return blocks_[i / kBlock]->items[i % kBlock]; }

  /// Overwrites landmark i; clones its block first when another map shares it.
  void set(int i, const Vector& mean, const Eigen::Matrix<double, D, D>& covariance) {
    assert(i >= 0 && i < size_);
    Block& b = writable(i / kBlock);
    Landmark& l = b.items[i % kBlock];
    l.mean = mean;
    l.covariance = covariance;
    refresh(b);
  }

  /// Appends a landmark (a new block when the last one is full); returns its index.
  int push_back(const Landmark& landmark) {
    if (size_ % kBlock == 0) blocks_.push_back(std::make_shared<Block>());
    Block& b = writable(size_ / kBlock);
    b.items[b.size++] = landmark;
    refresh(b);
    return size_++;
  }

  void clear() {
    blocks_.clear();
    size_ = 0;
  }

  /// Whether block b is the same object in both maps (for tests and the memory count).
  bool shares_block(const ParticleMap& other, int b) const {
    return b < blocks() && b < other.blocks() && blocks_[b] == other.blocks_[b];
  }
  const void* block_identity(int b) const { return blocks_[b].get(); }
  /// Bytes of this map's own storage, not counting its blocks.
  std::size_t own_bytes() const { return sizeof(*this) + blocks_.capacity() * sizeof(std::shared_ptr<Block>); }

 private:
  Block& writable(int b) {
    std::shared_ptr<Block>& p = blocks_[b];
    if (p.use_count() > 1) p = std::make_shared<Block>(*p);
    return *p;
  }

  static void refresh(Block& b) {
    b.lo = b.hi = b.items[0].mean;
    b.max_trace = b.items[0].covariance.trace();
    for (int k = 1; k < b.size; ++k) {
      b.lo = b.lo.cwiseMin(b.items[k].mean);
      b.hi = b.hi.cwiseMax(b.items[k].mean);
      b.max_trace = std::max(b.max_trace, b.items[k].covariance.trace());
    }
  }

  std::vector<std::shared_ptr<Block>> blocks_;
  int size_ = 0;
};

}  // namespace explora
