cmake_minimum_required(VERSION 3.16)
project(ncsfm VERSION 0.1.0 LANGUAGES CXX)

option(NCSFM_BUILD_TESTS "Build the unit tests" ON)
option(NCSFM_BUILD_APPS "Build the command-line tools" ON)
option(NCSFM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(NCSFM_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, never -march=native: binaries must run on any x86-64 machine.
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

if(NCSFM_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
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
if(NCSFM_BUILD_TESTS OR NCSFM_BUILD_BENCHMARKS)
  find_package(opengv REQUIRED)
endif()
if(NCSFM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(NCSFM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(src/ncsfm)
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
