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
