#include "triprtd/common/file_io.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace triprtd {
namespace {

std::string Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(WriteFileAtomically, ReplacesTheFileAndLeavesNoTemporary) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "triprtd_file_io_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "a.json";
  ASSERT_TRUE(WriteFileAtomically(file, "first\n"));
  ASSERT_TRUE(WriteFileAtomically(file, std::string("second\0binary", 13)));
  EXPECT_EQ(Slurp(file), std::string("second\0binary", 13));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  std::filesystem::remove_all(dir);
}

TEST(WriteFileAtomically, ErrorNamesTheFile) {
  const std::filesystem::path file = "/nonexistent_dir_for_triprtd/x.json";
  const Result<void> written = WriteFileAtomically(file, "x");
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find("/nonexistent_dir_for_triprtd/x.json"), std::string::npos)
      << written.error().message;
}

}  // namespace
}  // namespace triprtd
