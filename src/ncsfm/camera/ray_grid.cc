#include "ncsfm/camera/ray_grid.h"

#include <array>
#include <cstring>

#include "ncsfm/camera/param_check.h"
#include "ncsfm/util/atomic_file.h"

namespace ncsfm {
namespace {

constexpr char kMagic[8] = {'N', 'C', 'S', 'F', 'M', 'G', 'R', 'D'};
constexpr size_t kHeaderSize = 52;
constexpr size_t kNodeSize = 48;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

void PutF64(double d, std::string* out) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

uint32_t GetU32(const std::string& s, size_t offset) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(s[offset + i])) << (8 * i);
  return v;
}

double GetF64(const std::string& s, size_t offset) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(s[offset + i])) << (8 * i);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

std::string NodeName(int row, int col) {
  return "node (row " + std::to_string(row) + ", col " + std::to_string(col) + ")";
}

}  // namespace

namespace internal {

uint32_t Crc32(const char* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace internal

bool RayGrid::IsValid(std::string* error) const {
  using internal::Fail;
  if (num_cols < 2 || num_cols > kMaxRayGridSize) {
    return Fail(error, "num_cols: must be in [2, " + std::to_string(kMaxRayGridSize) + "], got " +
                           std::to_string(num_cols));
  }
  if (num_rows < 2 || num_rows > kMaxRayGridSize) {
    return Fail(error, "num_rows: must be in [2, " + std::to_string(kMaxRayGridSize) + "], got " +
                           std::to_string(num_rows));
  }
  if (!internal::CheckFinite("x0", x0, error) || !internal::CheckFinite("y0", y0, error) ||
      !internal::CheckPositive("dx", dx, error) || !internal::CheckPositive("dy", dy, error)) {
    return false;
  }
  const size_t n = static_cast<size_t>(num_rows) * static_cast<size_t>(num_cols);
  if (rays.size() != n) {
    return Fail(error, "rays: expected " + std::to_string(n) + " rays for " + std::to_string(num_cols) + "x" +
                           std::to_string(num_rows) + " nodes, got " + std::to_string(rays.size()));
  }
  for (int i = 0; i < num_rows; ++i) {
    for (int j = 0; j < num_cols; ++j) {
      const Ray& r = node(i, j);
      if (!r.origin.allFinite() || !r.direction.allFinite()) return Fail(error, NodeName(i, j) + ": non-finite ray");
      if (!(r.direction.norm() > 0.0)) return Fail(error, NodeName(i, j) + ": zero direction");
    }
  }
  return true;
}

std::string SerializeRayGrid(const RayGrid& grid) {
  std::string out(kMagic, sizeof(kMagic));
  out.reserve(kHeaderSize + kNodeSize * grid.rays.size() + 4);
  PutU32(kRayGridFileVersion, &out);
  PutU32(static_cast<uint32_t>(grid.num_cols), &out);
  PutU32(static_cast<uint32_t>(grid.num_rows), &out);
  for (double d : {grid.x0, grid.y0, grid.dx, grid.dy}) PutF64(d, &out);
  for (const Ray& r : grid.rays) {
    for (int k = 0; k < 3; ++k) PutF64(r.origin(k), &out);
    for (int k = 0; k < 3; ++k) PutF64(r.direction(k), &out);
  }
  PutU32(internal::Crc32(out.data(), out.size()), &out);
  return out;
}

bool ParseRayGrid(const std::string& bytes, const std::string& name, RayGrid* grid, std::string* error) {
  const auto fail = [&](const std::string& message) { return internal::Fail(error, name + ": " + message); };
  if (bytes.size() < kHeaderSize + 4) {
    return fail("truncated ray grid file: " + std::to_string(bytes.size()) + " bytes, the header alone needs " +
                std::to_string(kHeaderSize + 4));
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return fail("not a ray grid file (bad magic; expected \"NCSFMGRD\")");
  }
  const uint32_t version = GetU32(bytes, 8);
  if (version != kRayGridFileVersion) {
    return fail("unsupported ray grid version " + std::to_string(version) + " (this reader supports " +
                std::to_string(kRayGridFileVersion) + ")");
  }
  const uint32_t cols = GetU32(bytes, 12), rows = GetU32(bytes, 16);
  if (cols < 2 || cols > static_cast<uint32_t>(kMaxRayGridSize) || rows < 2 ||
      rows > static_cast<uint32_t>(kMaxRayGridSize)) {
    return fail("bad grid dimensions " + std::to_string(cols) + "x" + std::to_string(rows) + " (each must be in [2, " +
                std::to_string(kMaxRayGridSize) + "])");
  }
  const uint64_t nodes = static_cast<uint64_t>(cols) * rows;
  const uint64_t expected = kHeaderSize + kNodeSize * nodes + 4;
  if (bytes.size() < expected) {
    return fail("truncated ray grid file: " + std::to_string(bytes.size()) + " bytes, " + std::to_string(cols) + "x" +
                std::to_string(rows) + " nodes need " + std::to_string(expected));
  }
  if (bytes.size() > expected) {
    return fail("ray grid file has " + std::to_string(bytes.size() - expected) + " unexpected trailing bytes");
  }
  const uint32_t stored_crc = GetU32(bytes, expected - 4);
  if (internal::Crc32(bytes.data(), expected - 4) != stored_crc) {
    return fail("checksum mismatch: the ray grid file is corrupt");
  }
  RayGrid g;
  g.num_cols = static_cast<int>(cols);
  g.num_rows = static_cast<int>(rows);
  g.x0 = GetF64(bytes, 20);
  g.y0 = GetF64(bytes, 28);
  g.dx = GetF64(bytes, 36);
  g.dy = GetF64(bytes, 44);
  g.rays.resize(nodes);
  size_t offset = kHeaderSize;
  for (Ray& r : g.rays) {
    for (int k = 0; k < 3; ++k, offset += 8) r.origin(k) = GetF64(bytes, offset);
    for (int k = 0; k < 3; ++k, offset += 8) r.direction(k) = GetF64(bytes, offset);
  }
  std::string message;
  if (!g.IsValid(&message)) return fail(message);
  *grid = std::move(g);
  return true;
}

bool WriteRayGridFile(const std::string& path, const RayGrid& grid, std::string* error) {
  std::string message;
  if (!grid.IsValid(&message)) return internal::Fail(error, path + ": " + message);
  return WriteFileAtomically(path, SerializeRayGrid(grid), error);
}

bool ReadRayGridFile(const std::string& path, RayGrid* grid, std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  return ParseRayGrid(bytes, path, grid, error);
}

}  // namespace ncsfm
