#pragma once
// Linked-cell grid over the shear cell (periodic in x, bounded in y), built by a
// counting sort so that the disks of one cell are contiguous. Used to build the
// Verlet list.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gouge::dem {

class LinkedCells {
 public:
  // Bins points with x in [0, length) and y in [y_min, y_max]; cells are at least
  // `min_cell_size` wide in both directions.
  void build(const std::vector<double>& x, const std::vector<double>& y, std::size_t count, double length, double y_min,
             double y_max, double min_cell_size);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cell_x(double x) const;
  int cell_y(double y) const;
  // The most points for_each_near_cell can pass for one point: nine times the fullest cell.
  std::size_t max_near() const { return 9 * max_per_cell_; }
  std::size_t bytes() const {
    return (start_.capacity() + sorted_.capacity() + cell_of_.capacity()) * sizeof(std::uint32_t);
  }

  // Calls f(first, last) with the binned points [first, last) of each cell adjacent to
  // that of point i (binned by the last build), its own included: periodic in x without
  // visiting a cell twice when there are fewer than three columns. Each cell's points
  // are in ascending order.
  template <class F>
  void for_each_near_cell(std::size_t i, F&& f) const {
    const int cell = static_cast<int>(cell_of_[i]);
    const int cy = cell / nx_, cx = cell - cy * nx_;
    int columns[3] = {cx, 0, 0};
    int column_count = 1;
    if (nx_ > 1) columns[column_count++] = cx == 0 ? nx_ - 1 : cx - 1;
    if (nx_ > 2) columns[column_count++] = cx == nx_ - 1 ? 0 : cx + 1;
    for (int k = 0; k < column_count; ++k)
      for (int cyy = std::max(cy - 1, 0); cyy <= std::min(cy + 1, ny_ - 1); ++cyy) {
        const int c = cyy * nx_ + columns[k];
        f(sorted_.data() + start_[c], sorted_.data() + start_[c + 1]);
      }
  }

 private:
  int nx_ = 1, ny_ = 1;
  std::size_t max_per_cell_ = 0;
  double cell_width_ = 1, cell_height_ = 1, y_min_ = 0;
  std::vector<std::uint32_t> start_, sorted_, cell_of_;
};

}  // namespace gouge::dem
