# The Python module: otvec/ (the package, pure Python) around _otvec (pybind11, the pipeline).
# In the build tree it is build/python/otvec; `cmake --install` puts it where Debian's python3
# finds it (OTVEC_PYTHON_INSTALL_DIR under the prefix).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, beside its numpy and Dask
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(OTVEC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/otvec)
pybind11_add_module(otvec_python MODULE NO_EXTRAS otvec_module.cpp)  # no LTO: a faster build
set_target_properties(otvec_python PROPERTIES OUTPUT_NAME _otvec LIBRARY_OUTPUT_DIRECTORY ${OTVEC_PYTHON_DIR})
target_compile_options(otvec_python PRIVATE ${OTVEC_WARNINGS})
target_compile_definitions(otvec_python PRIVATE OTVEC_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(otvec_python PRIVATE otvec_cli_options otvec::otvec otvec::eval)

set(OTVEC_PYTHON_FILES __init__.py batch/__init__.py batch/__main__.py)
foreach(f ${OTVEC_PYTHON_FILES})
  configure_file(otvec/${f} ${OTVEC_PYTHON_DIR}/${f} COPYONLY)
endforeach()

set(OTVEC_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the Python package, under the prefix")
install(TARGETS otvec_python LIBRARY DESTINATION ${OTVEC_PYTHON_INSTALL_DIR}/otvec)
foreach(f ${OTVEC_PYTHON_FILES})
  get_filename_component(d ${f} DIRECTORY)
  install(FILES otvec/${f} DESTINATION ${OTVEC_PYTHON_INSTALL_DIR}/otvec/${d})
endforeach()

# For the tests (tests/CMakeLists.txt): the interpreter the module is built for.
set(OTVEC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
