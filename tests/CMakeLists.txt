find_package(GTest REQUIRED)
include(GoogleTest)

add_library(otvec_test_helpers STATIC helpers.cpp)
target_include_directories(otvec_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(otvec_test_helpers PUBLIC otvec::otvec GTest::gtest PRIVATE CGAL::CGAL)

function(otvec_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${OTVEC_WARNINGS})
  target_link_libraries(${name} PRIVATE otvec_test_helpers GTest::gtest_main ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

otvec_test(point_set_test)
otvec_test(transport_cost_test)
otvec_test(reconstruct_test)
otvec_test(cgal_agreement_test CGAL::CGAL)
