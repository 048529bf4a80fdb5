# The library: one folder per module (see docs/architecture.md).
# PCL is confined to libslam/registration/pcl_*.cpp, compiled into a separate
# object library so that no other translation unit pays for its templates.
file(GLOB_RECURSE SLAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SLAM_SOURCES EXCLUDE REGEX ".*/pcl_[^/]*\\.cpp$")

add_library(slam STATIC ${SLAM_SOURCES})
add_library(slam::slam ALIAS slam)
target_include_directories(slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(slam
  PUBLIC Eigen3::Eigen
  PRIVATE bathyslam_warnings Ceres::ceres yaml-cpp GDAL::GDAL TBB::tbb nanoflann::nanoflann
          OpenMP::OpenMP_CXX ${GEOGRAPHICLIB_LIBRARY})
# CHOLMOD (SuiteSparse, also Ceres' sparse Cholesky) for the chordal initialisation's solves.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# Only the file that includes it gets the path (a target-wide flag would rebuild everything).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/posegraph/chordal_init.cpp
                            PROPERTIES INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(slam PRIVATE ${CHOLMOD_LIBRARY})

file(GLOB SLAM_PCL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/pcl_*.cpp)
if(BATHYSLAM_WITH_PCL AND SLAM_PCL_SOURCES)
  find_package(PCL REQUIRED COMPONENTS common kdtree registration filters)
  add_library(slam_pcl OBJECT ${SLAM_PCL_SOURCES})
  target_include_directories(slam_pcl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
  target_compile_definitions(slam_pcl PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(slam_pcl PRIVATE Eigen3::Eigen bathyslam_warnings)
  # Eigen's SSE loads inlined into PCL's templates trip -Warray-bounds (a known false
  # positive of GCC 12); never let third-party template code fail a -Werror build.
  target_compile_options(slam_pcl PRIVATE -Wno-array-bounds -Wno-error)
  target_sources(slam PRIVATE $<TARGET_OBJECTS:slam_pcl>)
  target_link_libraries(slam PRIVATE ${PCL_LIBRARIES})
  target_compile_definitions(slam PRIVATE BATHYSLAM_WITH_PCL=1)
endif()
