find_package(GTest REQUIRED)
include(GoogleTest)

add_library(otvec_test_helpers STATIC helpers.cpp image_helpers.cpp)
target_include_directories(otvec_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(otvec_test_helpers PUBLIC otvec::otvec GTest::gtest ${OpenCV_LIBS} PRIVATE CGAL::CGAL)
target_include_directories(otvec_test_helpers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

function(otvec_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${OTVEC_WARNINGS})
  target_link_libraries(${name} PRIVATE otvec_test_helpers GTest::gtest_main ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

otvec_test(point_set_test)
otvec_test(point_set_defaults_test)
otvec_test(transport_cost_test)
target_include_directories(transport_cost_test PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the engine's nearest-segment search
otvec_test(reconstruct_test)
otvec_test(cgal_agreement_test otvec::eval CGAL::CGAL)
if(OTVEC_SANITIZE)
  target_compile_definitions(cgal_agreement_test PRIVATE OTVEC_SANITIZED=1)
endif()
otvec_test(raster_test)
target_include_directories(raster_test PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the front end's own distance transform
otvec_test(image_decode_test PNG::PNG JPEG::JPEG)
target_include_directories(image_decode_test PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the front end's PNG and JPEG decoders
otvec_test(width_test)
otvec_test(curves_test)
otvec_test(fills_test)
otvec_test(faint_lines_test)
target_include_directories(fills_test PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the boundary tracer
otvec_test(property_test)
otvec_test(export_test tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
otvec_test(plot_paths_test)
target_include_directories(plot_paths_test PRIVATE ${PROJECT_SOURCE_DIR}/src)  # the exporters' pen order

otvec_test(compare_test otvec::eval)
otvec_test(tidy_test)  # the whole stage, and one file per pass (src/tidy/)
target_sources(tidy_test PRIVATE tidy_snap_test.cpp tidy_bridge_test.cpp tidy_crossings_test.cpp
               tidy_merge_test.cpp tidy_undouble_test.cpp tidy_spurs_test.cpp tidy_forks_test.cpp
               tidy_straighten_test.cpp tidy_specks_test.cpp tidy_curves_test.cpp)

otvec_test(cli_test nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE OTVEC_BINARY="$<TARGET_FILE:otvec_cli>" OTVEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test otvec_cli)

# Hostile inputs through the command line; the timeout is the bound of the quadratic compare's test.
add_executable(hostile_inputs_test hostile_inputs_test.cpp)
target_compile_options(hostile_inputs_test PRIVATE ${OTVEC_WARNINGS})
target_link_libraries(hostile_inputs_test PRIVATE otvec_test_helpers GTest::gtest_main)
target_compile_definitions(hostile_inputs_test PRIVATE OTVEC_BINARY="$<TARGET_FILE:otvec_cli>")
add_dependencies(hostile_inputs_test otvec_cli)
gtest_discover_tests(hostile_inputs_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The installed package: a program outside the project finds it with find_package, links it and
# reads an image through it (not with sanitizers or fuzzing, whose flags a consumer would need).
if(NOT OTVEC_SANITIZE AND NOT OTVEC_FUZZ)
  add_test(NAME Package.InstalledLibraryServesAConsumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/package
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package-check -DIMAGE=${PROJECT_SOURCE_DIR}/samples/la02_church.png
                   -DPYTHON=${OTVEC_PYTHON_EXECUTABLE} -DPYDIR=${OTVEC_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check.cmake)
endif()

# Golden outputs: the bundled samples under several option sets hash to tests/golden/manifest.txt
# (a change that means to change outputs regenerates it with golden.py --update in the same
# commit). Not in the sanitizer build, whose other optimization level is not held to the bytes.
if(NOT OTVEC_SANITIZE AND NOT OTVEC_FUZZ)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Golden.OutputsMatchTheManifest
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py $<TARGET_FILE:otvec_cli>)
endif()

# What real tools read from the outputs: ezdxf's loader and auditor, Inkscape's page size and its
# DXF importer, the pen order against a plain reference (tests/readers, pytest).
if(OTVEC_BUILD_TOOLS AND NOT OTVEC_SANITIZE AND NOT OTVEC_FUZZ)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Readers.outputs
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/readers/test_readers.py)
  set_tests_properties(Readers.outputs PROPERTIES TIMEOUT 600 ENVIRONMENT
                       "PYTHONDONTWRITEBYTECODE=1;OTVEC_BINARY=$<TARGET_FILE:otvec_cli>")
endif()

# The Python module and its Dask batches (pytest, python/tests): the module against the command
# line, and a LocalCluster of two worker processes.
if(OTVEC_BUILD_TOOLS AND OTVEC_BUILD_PYTHON)
  foreach(part module batch)
    add_test(NAME Python.${part}
             COMMAND ${OTVEC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/python/tests/test_${part}.py)
    set_tests_properties(Python.${part} PROPERTIES TIMEOUT 600 ENVIRONMENT
                         "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OTVEC_BINARY=$<TARGET_FILE:otvec_cli>")
  endforeach()
endif()
