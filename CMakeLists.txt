cmake_minimum_required(VERSION 3.25)
project(otvec VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Raster-image vectorizer by optimal-transport reconstruction")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OTVEC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OTVEC_BUILD_TOOLS "Build the otvec command line and benchmark" ON)
option(OTVEC_BUILD_BENCH "With the tools, also build otvec-bench" ON)
option(OTVEC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OTVEC_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(OTVEC_BUILD_PYTHON "Build the Python module (pybind11; not with sanitizers or fuzzing)" ON)
if(OTVEC_SANITIZE OR OTVEC_FUZZ)
  set(OTVEC_BUILD_PYTHON OFF)
endif()
if(OTVEC_BUILD_PYTHON)
  # The static libraries go into the module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

if(OTVEC_SANITIZE OR OTVEC_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OTVEC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-pdf cairo-ps cairo-png)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0)
find_package(tinyxml2 REQUIRED)
find_package(TBB REQUIRED)  # CGAL's parallel spatial sort (OpenCV's Debian package runs on it too)
find_package(PNG REQUIRED)  # PNG and JPEG read directly, other formats through OpenCV (src/raster/image_decode.cpp)
find_package(JPEG REQUIRED)

set(OTVEC_WARNINGS -Wall -Wextra)

add_library(otvec
  src/io/point_set.cpp
  src/memory/huge_pages.cpp
  src/memory/memory_limit.cpp
  src/transport/transport_cost.cpp
  src/transport/triangulation.cpp
  src/transport/engine_setup.cpp
  src/transport/engine_costs.cpp
  src/transport/engine_collapse.cpp
  src/transport/engine_relocation.cpp
  src/transport/engine_queues.cpp
  src/transport/engine_run.cpp
  src/transport/nearest_segment.cpp
  src/transport/reconstruct.cpp
  src/raster/image_points.cpp
  src/raster/pixel_points.cpp
  src/raster/stroke_width.cpp
  src/raster/image_decode.cpp
  src/raster/image_allocator.cpp
  src/raster/image_header.cpp
  src/raster/image_file.cpp
  src/raster/page_distance.cpp
  src/export/polylines.cpp
  src/curves/curve_crossings.cpp
  src/curves/fit_curves.cpp
  src/curves/ink_along.cpp
  src/curves/flatten_curve.cpp
  src/export/page.cpp
  src/export/safe_file.cpp
  src/export/line_art_writer.cpp
  src/export/svg_writer.cpp
  src/export/draw_page.cpp
  src/export/plot_paths.cpp
  src/export/pen_order.cpp
  src/export/data_writers.cpp
  src/export/dxf_writer.cpp
  src/tidy/tidy.cpp
  src/tidy/graph.cpp
  src/tidy/snap.cpp
  src/tidy/bridge.cpp
  src/tidy/crossings.cpp
  src/tidy/merge.cpp
  src/tidy/undouble.cpp
  src/tidy/spurs.cpp
  src/tidy/forks.cpp
  src/tidy/straighten.cpp
  src/tidy/specks.cpp
  src/tidy/curves.cpp
  src/pipeline/vectorize.cpp
  src/pipeline/version.cpp
  src/pipeline/ink_colours.cpp
  src/pipeline/point_scale.cpp
  src/outline/fill_regions.cpp
  src/outline/boundary_loops.cpp
  src/outline/outlines.cpp
)
add_library(otvec::otvec ALIAS otvec)
set_source_files_properties(src/pipeline/version.cpp PROPERTIES COMPILE_DEFINITIONS OTVEC_VERSION="${PROJECT_VERSION}")
# Its vector versions must round as the plain one does (the same results on every processor).
set_source_files_properties(src/transport/nearest_segment.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_target_properties(otvec PROPERTIES EXPORT_NAME otvec)
target_include_directories(otvec PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(otvec PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(otvec PRIVATE ${OTVEC_WARNINGS})
# Not OpenCV's imgcodecs: loaded at run time for formats other than PNG and JPEG (image_decode.cpp).
# (nlohmann-json is header-only: a consumer of the installed package does not need it)
target_link_libraries(otvec PRIVATE CGAL::CGAL opencv_core opencv_imgproc PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS}
                      PkgConfig::CAIRO $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> TBB::tbb)
set_source_files_properties(src/raster/image_decode.cpp PROPERTIES
  COMPILE_DEFINITIONS "OTVEC_IMGCODECS_LIBRARY=\"$<TARGET_FILE:opencv_imgcodecs>\"")
target_compile_definitions(otvec PRIVATE CGAL_LINKED_WITH_TBB)
target_include_directories(otvec SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The evaluation code, apart from the product: otvec compare (SVG reading, rendering with
# librsvg, scoring) and CGAL's package as a baseline. Not installed.
add_library(otvec_eval STATIC
  src/baseline/cgal_baseline.cpp
  src/compare/svg_read.cpp
  src/compare/ink_compare.cpp
  src/compare/drawing_cost.cpp
)
add_library(otvec::eval ALIAS otvec_eval)
target_include_directories(otvec_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(otvec_eval PRIVATE ${OTVEC_WARNINGS})
target_link_libraries(otvec_eval PUBLIC otvec::otvec PRIVATE CGAL::CGAL opencv_core opencv_imgproc PkgConfig::CAIRO
                      PkgConfig::RSVG tinyxml2::tinyxml2 TBB::tbb)
target_compile_definitions(otvec_eval PRIVATE CGAL_LINKED_WITH_TBB)
target_include_directories(otvec_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

if(OTVEC_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  # The command line's options (names, defaults, checks) and statistics: the CLI's and the Python module's.
  add_library(otvec_cli_options STATIC tools/cli_options.cpp tools/cli_stats.cpp tools/help_text.cpp)
  target_include_directories(otvec_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_compile_options(otvec_cli_options PRIVATE ${OTVEC_WARNINGS})
  target_compile_definitions(otvec_cli_options PRIVATE OTVEC_VERSION="${PROJECT_VERSION}")
  target_link_libraries(otvec_cli_options PUBLIC otvec::otvec CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_executable(otvec_cli tools/otvec_main.cpp tools/stdin_input.cpp tools/compare_command.cpp)
  set_target_properties(otvec_cli PROPERTIES OUTPUT_NAME otvec)
  target_compile_options(otvec_cli PRIVATE ${OTVEC_WARNINGS})
  target_compile_definitions(otvec_cli PRIVATE OTVEC_VERSION="${PROJECT_VERSION}")
  target_link_libraries(otvec_cli PRIVATE otvec_cli_options otvec::otvec otvec::eval CLI11::CLI11 nlohmann_json::nlohmann_json
                        opencv_core opencv_imgproc PkgConfig::CAIRO)
  target_include_directories(otvec_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  install(TARGETS otvec_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(OTVEC_BUILD_TOOLS AND OTVEC_BUILD_BENCH)
  add_executable(otvec_bench tools/otvec_bench.cpp)
  set_target_properties(otvec_bench PROPERTIES OUTPUT_NAME otvec-bench)
  target_compile_options(otvec_bench PRIVATE ${OTVEC_WARNINGS})
  target_link_libraries(otvec_bench PRIVATE otvec::otvec otvec::eval CGAL::CGAL CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
  target_include_directories(otvec_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

if(OTVEC_BUILD_TOOLS AND OTVEC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(OTVEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OTVEC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install rules and an exported package so that find_package(otvec) works.
include(CMakePackageConfigHelpers)
install(TARGETS otvec EXPORT otvecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES docs/otvec.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY include/otvec DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN cgal_baseline.h EXCLUDE PATTERN svg_read.h EXCLUDE PATTERN ink_compare.h EXCLUDE
        PATTERN drawing_cost.h EXCLUDE)  # the evaluation code's: not installed
install(EXPORT otvecTargets NAMESPACE otvec:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otvec)
configure_package_config_file(cmake/otvecConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/otvecConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otvec)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/otvecConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/otvecConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/otvecConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/otvec)
