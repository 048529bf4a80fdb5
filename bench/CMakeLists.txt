# Benchmarks: each bench/*.cpp is one program; bench/*.sh drive the CLI.
# The default sample-data path is compiled in (overridable with BATHYSLAM_DATA).
set(BATHYSLAM_BENCH_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real sample data for the benchmarks")
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE slam::slam bathyslam_warnings)
  target_compile_definitions(${name} PRIVATE BATHYSLAM_DATA_DIR="${BATHYSLAM_BENCH_DATA_DIR}"
                             BATHYSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# bench_filters times PCL's statistical outlier removal and MLS next to ours. PCL is
# confined to baselines/pcl_filters.cpp (its headers compile slowly and trip
# -Warray-bounds inside Eigen, hence no -Werror there, as for libslam's slam_pcl).
option(BATHYSLAM_BENCH_PCL "Time PCL's filters next to ours in bench_filters" ${BATHYSLAM_WITH_PCL})
target_include_directories(bench_filters PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(BATHYSLAM_BENCH_PCL)
  find_package(PCL REQUIRED COMPONENTS common search filters surface)
  add_library(bench_pcl_filters OBJECT baselines/pcl_filters.cpp)
  target_include_directories(bench_pcl_filters PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_pcl_filters PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(bench_pcl_filters PRIVATE Eigen3::Eigen bathyslam_warnings)
  target_compile_options(bench_pcl_filters PRIVATE -Wno-array-bounds -Wno-error)
  target_sources(bench_filters PRIVATE $<TARGET_OBJECTS:bench_pcl_filters>)
  target_link_libraries(bench_filters PRIVATE ${PCL_LIBRARIES})
else()
  target_sources(bench_filters PRIVATE baselines/pcl_filters_none.cpp)
endif()
