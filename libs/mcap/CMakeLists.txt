# MCAP recording files, written and read from the published specification (no MCAP library is
# packaged for Debian). Beside the layers like transport; used by services and tools.
# libzstd compresses chunks, zlib's crc32() provides the spec's CRC-32; both stay private.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
triprtd_cc_library(NAME mcap
  SRCS src/compression.cc src/data_scan.cc src/encoding.cc src/reader.cc src/records.cc
       src/writer.cc
  DEPS triprtd::common
  PRIVATE_DEPS PkgConfig::ZSTD ZLIB::ZLIB)
