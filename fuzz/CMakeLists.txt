# libFuzzer targets (clang only; the top-level CMakeLists.txt adds this folder when NCSFM_BUILD_FUZZERS=ON,
# sanitizes everything with -fsanitize=address,undefined and adds libFuzzer's coverage instrumentation,
# -fsanitize=fuzzer-no-link, to the sources that ncsfm_fuzz_coverage names and to the sources here). Run them
# with scripts/fuzz.sh; fuzz/README.md lists the targets, their contracts and the seed corpora.
add_library(ncsfm_fuzz_support STATIC fuzz_support.cc ray_decoder.cc)
target_link_libraries(ncsfm_fuzz_support PUBLIC ncsfm_geometry ncsfm_io Eigen3::Eigen)
target_compile_options(ncsfm_fuzz_support PRIVATE -Wall -Wextra -fsanitize=fuzzer-no-link)

# ncsfm_add_fuzzer(NAME <name> SRCS ... LINK_LIBS ...): the executable fuzz_<name>; its seed corpus is
# fuzz/corpus/<name>/ and its dictionary, if any, fuzz/dict/<name>.dict.
function(ncsfm_add_fuzzer)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK_LIBS" ${ARGN})
  set(target fuzz_${ARG_NAME})
  add_executable(${target} ${ARG_SRCS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -fsanitize=fuzzer-no-link)
  target_link_libraries(${target} PRIVATE ncsfm_fuzz_support ${ARG_LINK_LIBS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY NCSFM_FUZZERS ${ARG_NAME})
endfunction()

ncsfm_add_fuzzer(NAME ray_file SRCS ray_file_fuzzer.cc LINK_LIBS ncsfm_io)
ncsfm_add_fuzzer(NAME match_file SRCS match_file_fuzzer.cc LINK_LIBS ncsfm_io)
ncsfm_add_fuzzer(NAME result_json SRCS result_json_fuzzer.cc LINK_LIBS ncsfm_io)
ncsfm_add_fuzzer(NAME classify_rays SRCS classify_rays_fuzzer.cc LINK_LIBS ncsfm_classify)
ncsfm_add_fuzzer(NAME camera_file SRCS camera_file_fuzzer.cc LINK_LIBS ncsfm_camera nlohmann_json::nlohmann_json)
# The two-view entry point: only once its implementation (the ncsfm_twoview library) is in the tree.
if(TARGET ncsfm_twoview)
  ncsfm_add_fuzzer(NAME estimate_relative_pose SRCS estimate_relative_pose_fuzzer.cc LINK_LIBS ncsfm_twoview)
endif()

# `ncsfm_fuzzers` builds them all; build/fuzz/fuzzers.txt lists their names for scripts/fuzz.sh.
get_property(fuzzers GLOBAL PROPERTY NCSFM_FUZZERS)
set(fuzzer_targets ${fuzzers})
list(TRANSFORM fuzzer_targets PREPEND fuzz_)
add_custom_target(ncsfm_fuzzers DEPENDS ${fuzzer_targets})
string(REPLACE ";" "\n" fuzzer_lines "${fuzzers}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${fuzzer_lines}\n")
