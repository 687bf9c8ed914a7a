#include "ncsfm/io/file_metadata.h"

#include <gtest/gtest.h>

namespace ncsfm {
namespace {

TEST(FindMetadata, ReturnsTheFirstValueOfAKey) {
  const FileMetadata metadata = {{"units", "m"}, {"tag", "a"}, {"tag", "b"}, {"empty", ""}};
  EXPECT_EQ(FindMetadata(metadata, "units"), "m");
  EXPECT_EQ(FindMetadata(metadata, "tag"), "a");
  EXPECT_EQ(FindMetadata(metadata, "empty"), "");
  EXPECT_EQ(FindMetadata(metadata, "Units"), std::nullopt);  // case-sensitive
  EXPECT_EQ(FindMetadata({}, "units"), std::nullopt);
}

TEST(IsValidMetadataKey, LettersDigitsUnderscoreDotDash) {
  for (const char* key : {"units", "camera", "a", "A_b.c-9", "0", "x-slit"}) {
    EXPECT_TRUE(IsValidMetadataKey(key)) << key;
  }
  for (const char* key : {"", "two words", "a:b", "tab\t", "#", "ü", "a/b"}) {
    EXPECT_FALSE(IsValidMetadataKey(key)) << key;
  }
}

}  // namespace
}  // namespace ncsfm
