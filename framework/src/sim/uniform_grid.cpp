#include "lvo/sim/uniform_grid.hpp"

#include <limits>

namespace lvo::sim {

void UniformGrid::build(const std::vector<Primitive>& primitives, double cell_m) {
  bounds_ = Aabb{};
  for (const Primitive& p : primitives) bounds_.extend(p.bounds);
  cells_.clear();
  items_.clear();
  if (primitives.empty()) return;
  // A little margin so points exactly on the outer faces still fall inside.
  bounds_.min -= Eigen::Vector3d::Constant(1e-3);
  bounds_.max += Eigen::Vector3d::Constant(1e-3);
  cell_m_ = cell_m;
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds_.max.x() - bounds_.min.x()) / cell_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds_.max.y() - bounds_.min.y()) / cell_m)));
  const auto n_cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cells_.assign(n_cells, Cell{});
  for (Cell& c : cells_) {
    c.z_min = std::numeric_limits<float>::max();
    c.z_max = std::numeric_limits<float>::lowest();
  }

  const auto cell_range = [&](const Primitive& p, int& x0, int& x1, int& y0, int& y1) {
    x0 = std::clamp(static_cast<int>(std::floor((p.bounds.min.x() - bounds_.min.x()) / cell_m_)), 0, nx_ - 1);
    x1 = std::clamp(static_cast<int>(std::floor((p.bounds.max.x() - bounds_.min.x()) / cell_m_)), 0, nx_ - 1);
    y0 = std::clamp(static_cast<int>(std::floor((p.bounds.min.y() - bounds_.min.y()) / cell_m_)), 0, ny_ - 1);
    y1 = std::clamp(static_cast<int>(std::floor((p.bounds.max.y() - bounds_.min.y()) / cell_m_)), 0, ny_ - 1);
  };
  // Two passes (count, then fill) give one contiguous index array: cache friendly and small.
  for (const Primitive& p : primitives) {
    int x0, x1, y0, y1;
    cell_range(p, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        Cell& c = cells_[static_cast<std::size_t>(y) * nx_ + x];
        ++c.count;
        c.z_min = std::min(c.z_min, static_cast<float>(p.bounds.min.z() - 1e-3));
        c.z_max = std::max(c.z_max, static_cast<float>(p.bounds.max.z() + 1e-3));
      }
  }
  uint32_t offset = 0;
  for (Cell& c : cells_) {
    c.first = offset;
    offset += c.count;
    c.count = 0;
  }
  items_.resize(offset);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    int x0, x1, y0, y1;
    cell_range(primitives[i], x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        Cell& c = cells_[static_cast<std::size_t>(y) * nx_ + x];
        items_[c.first + c.count++] = static_cast<uint32_t>(i);
      }
  }
}

}  // namespace lvo::sim
