#pragma once
/// What the libFuzzer targets share: the loaders under test take file paths, so the input is
/// written to a file in a directory of this process's own, removed at exit.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include <unistd.h>

namespace triprtd::fuzz {

/// This process's scratch directory (created on first use, removed at exit; parallel fuzzing
/// jobs each get their own). The path is never destroyed: the exit handler is registered while
/// the static is still being built, so a static path's destructor would run before the handler
/// and leave it an empty path to remove (every run left its directory in /dev/shm).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path* const dir = [] {
    auto* d = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                        ("triprtd_fuzz." + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(), ec);
    });
    return d;
  }();
  return *dir;
}

/// Writes the input to ScratchDir()/`name` (replacing it) and returns the path.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& name) {
  std::filesystem::path file = ScratchDir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

/// The source tree (fixtures the targets build their fixed context from): $TRIPRTD_SOURCE_DIR,
/// else the tree the target was configured from.
inline std::filesystem::path SourceDir() {
  if (const char* dir = std::getenv("TRIPRTD_SOURCE_DIR")) return dir;
  return TRIPRTD_FUZZ_SOURCE_DIR;
}

}  // namespace triprtd::fuzz
