#include "ncsfm/camera/ray_grid.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "ncsfm/util/atomic_file.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

RayGrid SmallGrid() {
  Random rng(5);
  RayGrid g;
  g.num_cols = 4, g.num_rows = 3;
  g.x0 = -0.5, g.y0 = 1.25, g.dx = 10.0, g.dy = 12.5;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d direction = rng.UnitVector3();  // one draw per statement
    g.rays.emplace_back(rng.NormalVector3(), direction);
  }
  return g;
}

// Overwrites 8 bytes at `offset` with a double and recomputes the checksum, as a buggy writer would.
std::string WithDoubleAt(std::string bytes, size_t offset, double value) {
  uint64_t v;
  std::memcpy(&v, &value, 8);
  for (int i = 0; i < 8; ++i) bytes[offset + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  const uint32_t crc = internal::Crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  return bytes;
}

std::string WithU32At(std::string bytes, size_t offset, uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<char>((value >> (8 * i)) & 0xFF);
  return bytes;
}

void ExpectParseError(const std::string& bytes, const std::string& expected_fragment) {
  RayGrid g;
  std::string error;
  EXPECT_FALSE(ParseRayGrid(bytes, "cam.grid", &g, &error));
  EXPECT_NE(error.find("cam.grid: "), std::string::npos) << error;
  EXPECT_NE(error.find(expected_fragment), std::string::npos) << error;
}

TEST(RayGrid, Crc32KnownValue) { EXPECT_EQ(internal::Crc32("123456789", 9), 0xCBF43926u); }

TEST(RayGrid, SerializeParseRoundTripIsExact) {
  const RayGrid g = SmallGrid();
  const std::string bytes = SerializeRayGrid(g);
  EXPECT_EQ(bytes.size(), 56u + 48u * 12u);
  EXPECT_EQ(bytes.substr(0, 8), "NCSFMGRD");
  RayGrid back;
  std::string error;
  ASSERT_TRUE(ParseRayGrid(bytes, "x", &back, &error)) << error;
  EXPECT_EQ(back.num_cols, 4);
  EXPECT_EQ(back.num_rows, 3);
  EXPECT_EQ(back.x0, g.x0);
  EXPECT_EQ(back.dy, g.dy);
  for (size_t k = 0; k < g.rays.size(); ++k) {
    EXPECT_EQ(back.rays[k].origin, g.rays[k].origin);
    EXPECT_EQ(back.rays[k].direction, g.rays[k].direction);
  }
  EXPECT_EQ(back.NodePixel(2, 3), Eigen::Vector2d(29.5, 26.25));
  EXPECT_EQ(back.node(1, 2).origin, g.rays[6].origin);
}

TEST(RayGrid, FileRoundTrip) {
  const std::string path = ::testing::TempDir() + "/ray_grid_test_" + std::to_string(::getpid()) + ".grid";
  std::string error;
  ASSERT_TRUE(WriteRayGridFile(path, SmallGrid(), &error)) << error;
  RayGrid back;
  ASSERT_TRUE(ReadRayGridFile(path, &back, &error)) << error;
  EXPECT_EQ(back.rays.size(), 12u);
  EXPECT_FALSE(ReadRayGridFile(path + ".missing", &back, &error));
  EXPECT_NE(error.find(".missing"), std::string::npos);
  std::remove(path.c_str());
  RayGrid bad = SmallGrid();
  bad.rays.pop_back();
  EXPECT_FALSE(WriteRayGridFile(path, bad, &error));
  EXPECT_NE(error.find("expected 12 rays"), std::string::npos) << error;
}

TEST(RayGrid, TruncatedFilesAreReported) {
  const std::string bytes = SerializeRayGrid(SmallGrid());
  for (size_t size : {size_t{0}, size_t{7}, size_t{40}, size_t{55}, size_t{300}, bytes.size() - 1}) {
    ExpectParseError(bytes.substr(0, size), "truncated");
  }
  ExpectParseError(bytes + "x", "trailing bytes");
}

TEST(RayGrid, CorruptFilesAreReported) {
  const std::string bytes = SerializeRayGrid(SmallGrid());
  std::string bad = bytes;
  bad[0] = 'X';
  ExpectParseError(bad, "bad magic");
  ExpectParseError(WithU32At(bytes, 8, 2), "unsupported ray grid version 2");
  ExpectParseError(WithU32At(bytes, 12, 1), "bad grid dimensions 1x3");
  ExpectParseError(WithU32At(bytes, 16, 0xFFFFFFFFu), "bad grid dimensions");
  ExpectParseError(WithU32At(bytes, 12, 5), "truncated");  // more nodes than the data hold
  // A flipped bit anywhere in the data is caught by the checksum.
  for (size_t offset : {size_t{25}, size_t{52}, size_t{300}, bytes.size() - 5}) {
    bad = bytes;
    bad[offset] ^= 0x10;
    ExpectParseError(bad, "checksum mismatch");
  }
  // Bad values with a valid checksum: named precisely.
  ExpectParseError(WithDoubleAt(bytes, 52 + 48 * 1 + 8, NAN), "node (row 0, col 1): non-finite ray");
  std::string zero = bytes;
  for (int k = 0; k < 3; ++k) zero = WithDoubleAt(zero, 52 + 48 * 5 + 24 + 8 * k, 0.0);
  ExpectParseError(zero, "node (row 1, col 1): zero direction");
  ExpectParseError(WithDoubleAt(bytes, 36, 0.0), "dx: must be > 0");
  ExpectParseError(WithDoubleAt(bytes, 20, INFINITY), "x0: must be a finite number");
}

TEST(RayGrid, IsValidNamesTheProblem) {
  std::string error;
  RayGrid g = SmallGrid();
  EXPECT_TRUE(g.IsValid(&error));
  g.num_cols = 1;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("num_cols"), std::string::npos);
  g = SmallGrid();
  g.dy = -1;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("dy"), std::string::npos);
  g = SmallGrid();
  g.rays[11].origin.x() = NAN;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("node (row 2, col 3)"), std::string::npos) << error;
}

}  // namespace
}  // namespace ncsfm
