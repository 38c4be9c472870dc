#pragma once
// Walk-surface images I_k (method §3.3): a walk surface W_k projected onto the
// horizontal plane as a binary raster, and the raster operations the navigation
// graph needs (small-hole filling, distance transform, Zhang–Suen thinning).
// Every image of a model shares one world-aligned lattice (cell corners at
// integer multiples of the cell size), so cells of two surfaces coincide.
#include <cstdint>
#include <vector>

namespace asiswalk::env {

struct ImageGrid {
  float cell = 0.05f;   // metres
  std::int64_t ix0 = 0, iy0 = 0;  // lattice index of cell (0, 0)
  int nx = 0, ny = 0;

  int index(int x, int y) const { return y * nx + x; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < nx && y < ny; }
  // Centre of cell (x, y) in world metres.
  float cx(int x) const { return (static_cast<float>(ix0 + x) + 0.5f) * cell; }
  float cy(int y) const { return (static_cast<float>(iy0 + y) + 0.5f) * cell; }
  // Cell of a world position (may be outside the image).
  int col(float x) const;
  int row(float y) const;
};

// The grid covering the plan bounding box [xmin, xmax] x [ymin, ymax] plus `margin` cells.
ImageGrid make_image_grid(float xmin, float ymin, float xmax, float ymax, float cell, int margin);

// Fills the 4-connected background components of `mask` (1 = surface) that do not
// touch the image border, have at most `max_area_cells` cells and contain no
// cell flagged in `keep_open` (an obstacle at body height: a dust bin's hole stays
// whatever its size). `keep_open` may be empty. Returns the number of cells filled.
std::size_t fill_small_holes(std::vector<std::uint8_t>& mask, const ImageGrid& grid,
                             std::size_t max_area_cells,
                             const std::vector<std::uint8_t>& keep_open);

// Exact Euclidean distance (in cells) from each cell to the nearest cell with
// mask == 0; cells outside the image count as 0, so the border is an edge too.
// Felzenszwalb–Huttenlocher two-pass transform.
std::vector<float> distance_to_edge(const std::vector<std::uint8_t>& mask, const ImageGrid& grid);

// Zhang–Suen thinning of `mask` to a one-pixel-wide 8-connected medial axis.
std::vector<std::uint8_t> thin_zhang_suen(const std::vector<std::uint8_t>& mask,
                                          const ImageGrid& grid);

}  // namespace asiswalk::env
