# Sanitizer and fuzzing builds (issue 9). Both are off by default and apply to every target of
# the tree, so they are meant for their own build directories (tools/sanitize.sh: build-asan/,
# tools/fuzz.sh: build-fuzz/), never build/.
#
#   TRIPRTD_SANITIZE=address,undefined  any compiler: every target compiled and linked with
#                                       -fsanitize=<list>; undefined behaviour aborts (no recovery).
#   TRIPRTD_FUZZ=ON                     clang only: the libFuzzer targets of tests/fuzz, with every
#                                       library compiled for libFuzzer's coverage (fuzzer-no-link)
#                                       and ASan+UBSan.
# System libraries (Fast DDS, Ipopt/MUMPS, yaml-cpp, …) are not instrumented; the suppressions
# that this needs are in tests/sanitizers/ and say why.
include_guard(GLOBAL)

set(TRIPRTD_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
option(TRIPRTD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan+UBSan everywhere)" OFF)

if(TRIPRTD_SANITIZE AND TRIPRTD_FUZZ)
  message(FATAL_ERROR "TRIPRTD_FUZZ already builds with address,undefined: leave TRIPRTD_SANITIZE empty")
endif()

if(TRIPRTD_SANITIZE)
  # Frame pointers for useful stacks from the fast unwinder; line tables only (-g1) keep the
  # reports readable without the link time of full debug info. -O1 (after the build type's -O3,
  # so it wins): the level the sanitizers are meant for, and instrumented Eigen/CGAL TUs compile
  # far faster than at -O3.
  add_compile_options(-fsanitize=${TRIPRTD_SANITIZE} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1 -O1)
  add_link_options(-fsanitize=${TRIPRTD_SANITIZE})
endif()

if(TRIPRTD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRIPRTD_FUZZ needs clang (libFuzzer); configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-16 (tools/fuzz.sh does)")
  endif()
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
    message(FATAL_ERROR "TRIPRTD_FUZZ needs clang >= 16 (clang ${CMAKE_CXX_COMPILER_VERSION} cannot "
                        "compile libstdc++ 12's <expected>)")
  endif()
  # libstdc++ 12 only declares std::expected when __cpp_concepts >= 202002L. Clang 16 implements
  # what it needs (P0848, conditionally trivial special members) but still advertises 201907L;
  # clang 19 is the first to say 202002L. CMake maps CXX_STANDARD 23 to -std=c++2b for clang 16.
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 19)
    add_compile_options(-D__cpp_concepts=202002L -Wno-macro-redefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g1 -O1)  # -O1: as for TRIPRTD_SANITIZE above
  add_link_options(-fsanitize=address,undefined)
endif()
