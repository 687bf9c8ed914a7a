cmake_minimum_required(VERSION 3.16)
project(ncsfm VERSION 0.1.0 LANGUAGES CXX)

option(NCSFM_BUILD_TESTS "Build the unit tests" ON)
option(NCSFM_BUILD_APPS "Build the command-line tools" ON)
option(NCSFM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(NCSFM_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NCSFM_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; see fuzz/README.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, never -march=native: binaries must run on any x86-64 machine. (One translation unit, the six-point
# solver, is built at -O3: src/ncsfm/solvers/CMakeLists.txt.)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(NCSFM_CCACHE ccache)
if(NCSFM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${NCSFM_CCACHE})
endif()

# Under ASan, GCC defines __SANITIZE_ADDRESS__ and Eigen then stops trusting glibc's 16-byte aligned
# malloc (Eigen/src/Core/util/Memory.h), switching aligned_malloc/aligned_free to its handmade
# over-allocating versions. Prebuilt libraries that instantiate the same Eigen templates (libopengv,
# libceres) use malloc/free, and the dynamic linker binds both to one copy: a bad free. ASan's malloc
# does return 16-byte aligned blocks on x86-64 (its chunks and redzones are multiples of 16), so
# restoring Eigen's default keeps the sanitized code ABI-compatible with those libraries.
set(NCSFM_SANITIZER_DEFINES -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
# Fuzzers (clang only) need the sanitizers too, so NCSFM_BUILD_FUZZERS implies NCSFM_ENABLE_SANITIZERS: one
# build directory then runs both the unit tests and the fuzz targets under ASan + UBSan (scripts/sanitize.sh,
# scripts/fuzz.sh). libFuzzer's coverage instrumentation goes only on the sources that decide what an input is
# (ncsfm_fuzz_coverage in cmake/NcsfmHelpers.cmake), not on the numerical code under them: fuzz/README.md.
set(NCSFM_FUZZING OFF)
if(NCSFM_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(NCSFM_FUZZING ON)
    set(NCSFM_ENABLE_SANITIZERS ON)
  else()
    message(WARNING "NCSFM_BUILD_FUZZERS needs clang (e.g. CXX=clang++-14); fuzz/ is skipped")
  endif()
endif()
if(NCSFM_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      ${NCSFM_SANITIZER_DEFINES})
  add_link_options(-fsanitize=address,undefined)
endif()
# Extra compile options for the unit tests' own sources only (not the libraries they test), e.g. -O0 in the
# sanitizer build (scripts/sanitize.sh): the test files are a third of the code and compile ~1.7x faster at
# -O0 than at -O1 under ASan + UBSan, and they spend their time in the libraries, which keep -O1.
set(NCSFM_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options for the unit-test sources (a ;-list)")
# Per-test timeout (s). Under ASan + UBSan the numerical tests run 15-25x slower than in Release; the heaviest
# (pose/pose_from_xslit_essential) took 125 s on one 2-core machine and over 300 s on a slower one
# (2026-12-23, with ctest -j2), so the sanitizer build allows 900 s rather than fail on a slow CI machine.
if(NCSFM_ENABLE_SANITIZERS)
  set(NCSFM_TEST_TIMEOUT 900)
else()
  set(NCSFM_TEST_TIMEOUT 300)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(NcsfmHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(glog REQUIRED)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(NCSFM_BUILD_APPS OR NCSFM_BUILD_TESTS)
  find_package(gflags REQUIRED)
endif()
# OpenGV: the library's five-point solver (solvers/central_relative_pose_5pt.cc); tests and benchmarks
# compare against it.
find_package(opengv REQUIRED)
if(NCSFM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(NCSFM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(src/ncsfm)
# apps/flag_check: the command-line check (bad flags exit 2, not gflags' 1) that ncsfm_calibrate and
# ncsfm_datagen share. Not installed.
if(TARGET gflags)
  add_library(ncsfm_flag_check STATIC apps/flag_check.cc)
  target_include_directories(ncsfm_flag_check PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_compile_options(ncsfm_flag_check PRIVATE -Wall -Wextra)
  target_link_libraries(ncsfm_flag_check PUBLIC gflags)
endif()
add_subdirectory(data_gen)
if(NCSFM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(NCSFM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(NCSFM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(NCSFM_FUZZING)
  add_subdirectory(fuzz)
endif()

# ---- Install: headers, libraries and a CMake package (find_package(ncsfm CONFIG)).
include(CMakePackageConfigHelpers)
install(DIRECTORY src/ncsfm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "testing" EXCLUDE)
install(EXPORT ncsfmTargets NAMESPACE ncsfm::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ncsfm)
configure_package_config_file(cmake/ncsfmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ncsfmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ncsfm)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ncsfmConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ncsfmConfig.cmake ${PROJECT_BINARY_DIR}/ncsfmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ncsfm)
