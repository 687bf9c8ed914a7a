#ifndef NCSFM_CAMERA_RAY_GRID_H_
#define NCSFM_CAMERA_RAY_GRID_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// Rays sampled on a regular grid of pixel nodes, as generic (per-pixel or per-grid-node) calibrations produce.
// Node (row i, col j) sits at pixel (x0 + j dx, y0 + i dy) and stores the ray seen there (origin where the light
// reaches the camera, direction towards the scene; directions need not be unit length).
struct RayGrid {
  int num_cols = 0;            // nodes along x, >= 2
  int num_rows = 0;            // nodes along y, >= 2
  double x0 = 0.0, y0 = 0.0;   // pixel of node (0, 0)
  double dx = 1.0, dy = 1.0;   // node spacing in pixels, > 0
  std::vector<Ray> rays;       // row-major: rays[i * num_cols + j]

  const Ray& node(int row, int col) const { return rays[static_cast<size_t>(row) * num_cols + col]; }
  Eigen::Vector2d NodePixel(int row, int col) const { return Eigen::Vector2d(x0 + col * dx, y0 + row * dy); }
  // Sizes (2 .. kMaxRayGridSize per axis, rays.size() = num_rows * num_cols), finite spacing > 0 and
  // origin, finite rays with nonzero directions. Messages name the node.
  bool IsValid(std::string* error) const;
};

inline constexpr int kMaxRayGridSize = 1 << 20;

// Ray-grid side file, format version 1 (binary, little-endian, IEEE-754 doubles):
//   offset  size  field
//   0       8     magic "NCSFMGRD"
//   8       4     uint32 version = 1
//   12      4     uint32 num_cols (>= 2)
//   16      4     uint32 num_rows (>= 2)
//   20      32    float64 x0, y0, dx, dy
//   52      48 N  N = num_rows * num_cols nodes, row-major, each float64 origin x, y, z, direction x, y, z
//   52+48N  4     uint32 CRC-32 (IEEE 802.3, as zlib's crc32) of all preceding bytes
// The file size must be exactly 56 + 48 N. Readers report (with the file name): truncated or oversized files,
// a bad magic, an unsupported version, bad dimensions or spacing, a checksum mismatch (corruption), and
// non-finite rays or zero directions (naming the node).
inline constexpr uint32_t kRayGridFileVersion = 1;

std::string SerializeRayGrid(const RayGrid& grid);
// `name` prefixes error messages (a file name).
bool ParseRayGrid(const std::string& bytes, const std::string& name, RayGrid* grid, std::string* error);
// Atomic write (util/atomic_file.h). Fails if !grid.IsValid().
bool WriteRayGridFile(const std::string& path, const RayGrid& grid, std::string* error);
bool ReadRayGridFile(const std::string& path, RayGrid* grid, std::string* error);

namespace internal {
// CRC-32 (reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF).
uint32_t Crc32(const char* data, size_t size);
}  // namespace internal

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_RAY_GRID_H_
