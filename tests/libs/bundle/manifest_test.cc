#include "triprtd/bundle/manifest.h"

#include <fstream>

#include <gtest/gtest.h>

namespace triprtd::bundle {
namespace {

std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("triprtd_bundle_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ManifestTest, Sha256OfKnownVector) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(ManifestTest, RoundTripAndVerify) {
  const auto dir = FreshDir("roundtrip");
  std::ofstream(dir / "gaits.json") << "{\"x\": 1}\n";
  Manifest m;
  m.config_hash = Sha256Hex("config");
  ASSERT_TRUE(AddFile(dir, "gaits.json", 3, &m).has_value());
  ASSERT_TRUE(WriteManifest(dir, m).has_value());
  Result<Manifest> read = ReadManifest(dir);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_EQ(read->config_hash, m.config_hash);
  EXPECT_TRUE(VerifyFile(dir, *read, "gaits.json", 3).has_value());

  // A changed file, a wrong version and an unlisted file are refused, naming the file.
  std::ofstream(dir / "gaits.json") << "{\"x\": 2}\n";
  Result<void> changed = VerifyFile(dir, *read, "gaits.json", 3);
  ASSERT_FALSE(changed.has_value());
  EXPECT_NE(changed.error().message.find("gaits.json: checksum mismatch"), std::string::npos);
  Result<void> version = VerifyFile(dir, *read, "gaits.json", 4);
  ASSERT_FALSE(version.has_value());
  EXPECT_NE(version.error().message.find("format_version 3"), std::string::npos);
  EXPECT_FALSE(VerifyFile(dir, *read, "reach.bin", 1).has_value());
  std::filesystem::remove_all(dir);
}

TEST(ManifestTest, MissingOrCorruptManifestIsNamed) {
  const auto dir = FreshDir("corrupt");
  Result<Manifest> missing = ReadManifest(dir);
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("manifest.json"), std::string::npos);
  std::ofstream(dir / "manifest.json") << "{ not json";
  Result<Manifest> corrupt = ReadManifest(dir);
  ASSERT_FALSE(corrupt.has_value());
  EXPECT_NE(corrupt.error().message.find("malformed manifest"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace triprtd::bundle
