#include "linked_cells.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::dem {

void LinkedCells::build(const std::vector<double>& x, const std::vector<double>& y, std::size_t count, double length,
                        double y_min, double y_max, double min_cell_size) {
  nx_ = std::max(1, static_cast<int>(std::floor(length / min_cell_size)));
  ny_ = std::max(1, static_cast<int>(std::floor((y_max - y_min) / min_cell_size)));
  cell_width_ = length / nx_;
  cell_height_ = std::max(y_max - y_min, min_cell_size) / ny_;
  y_min_ = y_min;

  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  start_.assign(cells + 1, 0);
  cell_of_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    cell_of_[i] = static_cast<std::uint32_t>(cell_y(y[i]) * nx_ + cell_x(x[i]));
    ++start_[cell_of_[i] + 1];
  }
  max_per_cell_ = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    max_per_cell_ = std::max<std::size_t>(max_per_cell_, start_[c + 1]);
    start_[c + 1] += start_[c];
  }
  sorted_.resize(count);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < count; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

int LinkedCells::cell_x(double x) const { return std::clamp(static_cast<int>(x / cell_width_), 0, nx_ - 1); }

int LinkedCells::cell_y(double y) const {
  return std::clamp(static_cast<int>((y - y_min_) / cell_height_), 0, ny_ - 1);
}

}  // namespace gouge::dem
