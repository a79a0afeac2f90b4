// A uniform grid of cubic cells over point indices, for neighbour searches within one cell size.
#ifndef DLAP_INTERNAL_CELL_GRID_H
#define DLAP_INTERNAL_CELL_GRID_H

#include <array>
#include <cstddef>
#include <unordered_map>
#include <vector>

namespace dlap {

namespace internal {

// Point indices bucketed in cubic cells: the points within one cell size of a point are in
// the 27 cells around its own.
class Cell_grid {
 public:
  using Cell = std::array<long, 3>;
  template <class CellOf>
  Cell_grid(std::size_t n, CellOf cell_of) {
    for (std::size_t i = 0; i < n; ++i) cells_[cell_of(i)].push_back(i);
  }
  template <class Visit>
  void for_each_around(const Cell& c, Visit&& visit) const {
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells_.end()) continue;
          for (std::size_t r : it->second) visit(r);
        }
  }

 private:
  struct Hash {
    std::size_t operator()(const Cell& c) const { return std::size_t(c[0] * 73856093L ^ c[1] * 19349663L ^ c[2] * 83492791L); }
  };
  std::unordered_map<Cell, std::vector<std::size_t>, Hash> cells_;
};

}  // namespace internal

}  // namespace dlap

#endif
