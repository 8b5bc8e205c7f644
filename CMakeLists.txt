cmake_minimum_required(VERSION 3.22)
project(zomefab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# OpenVDB's find module (it also needs Boost.Iostreams, Blosc, Imath and zlib).
find_package(OpenVDB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)  # the report's PNG pictures
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MAXFLOW REQUIRED IMPORTED_TARGET maxflow)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # the tests read the 3MF back
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)  # meshes named by content (fuse_cache.hpp)
# The programs' allocator (not the library's: a program chooses its own): gperftools' tcmalloc.
# glibc's malloc slows down as a build's heap fragments around what it keeps (the cut's band, the
# caches): rocker-arm at 400 mm spent 18 % of its CPU samples in malloc and free, the peg stage
# 29 -> 44 s once the band was kept; with tcmalloc the build takes 0.84 of the time
# (docs/benchmarks.md). Linked past --as-needed: nothing calls it by name, it replaces malloc.
pkg_check_modules(TCMALLOC REQUIRED libtcmalloc_minimal)
find_library(TCMALLOC_LIBRARY NAMES ${TCMALLOC_LIBRARIES} HINTS ${TCMALLOC_LIBRARY_DIRS} REQUIRED)
function(zomefab_use_tcmalloc target)
  target_link_libraries(${target} PRIVATE "-Wl,--push-state,--no-as-needed" ${TCMALLOC_LIBRARY} "-Wl,--pop-state")
endfunction()

# libFuzzer targets for the readers of untrusted input (fuzz/, scripts/fuzz.sh): clang only, in a
# build folder of their own. Off by default: the normal build and CI neither need nor see them.
option(ZOMEFAB_FUZZ "Build the libFuzzer targets in fuzz/ (clang; library with ASan and UBSan)" OFF)
if(ZOMEFAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZOMEFAB_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14); see scripts/fuzz.sh")
  endif()
  # The library is instrumented for coverage without libFuzzer's main; the targets add it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
if(ZOMEFAB_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(app)

  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
