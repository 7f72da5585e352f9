# MCAP recording files, written and read from the published specification (no MCAP library is
# packaged for Debian). Beside the layers like transport; used by services and tools.
# libzstd and liblz4 (de)compress chunks, zlib's crc32() provides the spec's CRC-32; all private.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
find_package(ZLIB REQUIRED)
triprtd_cc_library(NAME mcap
  SRCS src/compression.cc src/data_scan.cc src/encoding.cc src/reader.cc src/records.cc
       src/writer.cc
  DEPS triprtd::common
  PRIVATE_DEPS PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
