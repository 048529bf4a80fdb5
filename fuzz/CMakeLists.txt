# libFuzzer targets (option BATHYSLAM_BUILD_FUZZERS, clang only): one per vendor reader, the
# interchange CSV survey, the binary pings (pings.bin), the YAML configuration and the g2o reader. Each target compiles the
# sources under test itself with AddressSanitizer + UBSan; the rest of the library (Ceres,
# GDAL, ...) is linked uninstrumented. Run: scripts/fuzz.sh
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BATHYSLAM_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -g)
set(FUZZ_SOURCES
    ${PROJECT_SOURCE_DIR}/libslam/io/kongsberg_all.cpp ${PROJECT_SOURCE_DIR}/libslam/io/kmall.cpp
    ${PROJECT_SOURCE_DIR}/libslam/io/gsf.cpp ${PROJECT_SOURCE_DIR}/libslam/io/xtf.cpp
    ${PROJECT_SOURCE_DIR}/libslam/io/vendor.cpp
    ${PROJECT_SOURCE_DIR}/libslam/io/vendor_summary.cpp ${PROJECT_SOURCE_DIR}/libslam/core/georef.cpp
    ${PROJECT_SOURCE_DIR}/libslam/core/survey.cpp ${PROJECT_SOURCE_DIR}/libslam/io/vendor_gates.cpp
    ${PROJECT_SOURCE_DIR}/libslam/io/plausibility.cpp ${PROJECT_SOURCE_DIR}/libslam/core/progress.cpp)
add_library(fuzz_readers OBJECT ${FUZZ_SOURCES})
target_include_directories(fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR}/libslam
                                                ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(fuzz_readers PRIVATE Eigen3::Eigen bathyslam_warnings)
target_compile_options(fuzz_readers PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                            -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
foreach(reader kongsberg_all kmall gsf xtf)
  add_executable(fuzz_${reader} fuzz_reader.cpp $<TARGET_OBJECTS:fuzz_readers>)
  target_compile_definitions(fuzz_${reader} PRIVATE FUZZ_PARSE=parse_${reader})
  target_include_directories(fuzz_${reader} PRIVATE ${PROJECT_SOURCE_DIR}/libslam
                                                    ${GEOGRAPHICLIB_INCLUDE_DIR})
  target_link_libraries(fuzz_${reader} PRIVATE Eigen3::Eigen ${GEOGRAPHICLIB_LIBRARY}
                                               bathyslam_warnings)
  target_compile_options(fuzz_${reader} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_${reader} PRIVATE ${FUZZ_FLAGS})
endforeach()

# Targets over other parts: the CSV survey and g2o readers compile their (few) sources
# instrumented; the YAML configuration validates through most modules, so the instrumented
# config_yaml.cpp is linked before the uninstrumented library (its symbols are the ones used).
set(FUZZ_OTHER_TARGETS
    "survey_csv:io/survey_csv.cpp io/csv_reader.cpp io/plausibility.cpp core/atomic_file.cpp core/georef.cpp core/survey.cpp"
    "g2o:posegraph/g2o_io.cpp posegraph/information.cpp posegraph/pose_graph.cpp posegraph/solver_threads.cpp posegraph/edge_residual.cpp posegraph/sesync_objective.cpp core/atomic_file.cpp"
    "config_yaml:config/config_yaml.cpp"
    "pings_bin:io/pings_bin.cpp io/plausibility.cpp core/atomic_file.cpp core/progress.cpp core/survey.cpp")
foreach(entry ${FUZZ_OTHER_TARGETS})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 files)
  separate_arguments(files)
  list(TRANSFORM files PREPEND ${PROJECT_SOURCE_DIR}/libslam/)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${files})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/libslam
                                                  ${GEOGRAPHICLIB_INCLUDE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE Eigen3::Eigen yaml-cpp ${GEOGRAPHICLIB_LIBRARY}
                                             bathyslam_warnings)
  target_compile_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
endforeach()
target_link_libraries(fuzz_g2o PRIVATE Ceres::ceres OpenMP::OpenMP_CXX)
target_link_libraries(fuzz_config_yaml PRIVATE slam::slam)
