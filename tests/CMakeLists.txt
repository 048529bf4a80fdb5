# One GoogleTest binary per module folder under tests/ (tests/<module>/*_test.cpp).
include(GoogleTest)
set(BATHYSLAM_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real sample data (overridable at run time with BATHYSLAM_DATA)")
file(GLOB TEST_MODULES LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_MODULES})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB module_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(module_sources)
      add_executable(test_${module} ${module_sources} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
      target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(test_${module} PRIVATE slam::slam GTest::gtest bathyslam_warnings)
      target_compile_definitions(test_${module} PRIVATE
        BATHYSLAM_DATA_DIR="${BATHYSLAM_DATA_DIR}"
        BATHYSLAM_BIN="$<TARGET_FILE:bathyslam>"
        BATHYSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      add_dependencies(test_${module} bathyslam)
      gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# test_report decodes the map images again (GDAL's PNG driver).
if(TARGET test_report)
  target_link_libraries(test_report PRIVATE GDAL::GDAL)
endif()
# test_pipeline parses metrics.json with GDAL's JSON reader.
if(TARGET test_pipeline)
  target_link_libraries(test_pipeline PRIVATE GDAL::GDAL)
endif()
# test_uncertainty opens dem.bag and dem_uncertainty.tif with GDAL (bands, CRS).
if(TARGET test_uncertainty)
  target_link_libraries(test_uncertainty PRIVATE GDAL::GDAL)
endif()

# Include direction in libslam/ (scripts/check_layers.sh, docs/architecture.md "Layers"):
# an upward or sideways include fails the suite.
add_test(NAME include_layers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh)
# Function length in libslam/ (scripts/check_function_length.py): a function over 80 lines
# fails the suite unless scripts/long_functions.txt lists it with its reason.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME function_length
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py)
else()
  message(WARNING "python3 not found: the function_length test is not registered "
                  "(scripts/deps.sh --tests installs it)")
endif()

# The QC report in a real browser: a small pockmarks survey simulated and run, its
# report.html drawn again by `bathyslam report` (byte-identical), then opened in headless
# Chromium (tests/browser/check_report.py). Skipped, loudly, where Chromium is missing.
# Screenshots stay in build/tests/report_in_chromium/screenshots for a person to look at.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME report_in_chromium
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_in_chromium.sh
                   $<TARGET_FILE:bathyslam> ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/report_in_chromium)
  set_tests_properties(report_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
else()
  message(WARNING "python3 not found: the report_in_chromium test is not registered")
endif()

# test_refine checks the refinement's Ceres cost functions directly.
if(TARGET test_refine)
  target_link_libraries(test_refine PRIVATE Ceres::ceres)
endif()

# Staged runs on real cluster engines (label `cluster`): scripts/cluster/parallel.sh (GNU
# parallel) and scripts/cluster/slurm_array.sh on a throw-away single-node Slurm, each checked
# against `run`'s nav_corrected.csv within 1 cm. Skipped, loudly, where the packages are missing
# (scripts/deps.sh --cluster installs slurm-wlm, munge and parallel).
if(Python3_Interpreter_FOUND)
  foreach(engine parallel slurm)
    add_test(NAME cluster_${engine}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/${engine}_equals_run.sh
                     $<TARGET_FILE:bathyslam> ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/cluster_${engine})
    set_tests_properties(cluster_${engine} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                         LABELS cluster RUN_SERIAL TRUE)
  endforeach()
endif()
