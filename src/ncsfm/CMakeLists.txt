# Modules, in dependency order (STYLE.md §2): a module may use only those above it.
# util <- geometry <- classify <- camera; geometry <- solvers <- pose <- twoview;
# io uses geometry, camera and classify; refine (Ceres) and ransac sit on top.
set(NCSFM_MODULE_DIRS util geometry classify camera io solvers pose twoview refine ransac sfm testing python)
foreach(dir ${NCSFM_MODULE_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

get_property(modules GLOBAL PROPERTY NCSFM_MODULES)
add_library(ncsfm INTERFACE)
target_link_libraries(ncsfm INTERFACE ${modules})
add_library(ncsfm::ncsfm ALIAS ncsfm)
install(TARGETS ncsfm EXPORT ncsfmTargets)
