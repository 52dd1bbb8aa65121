# The Python module `pdrnav` (docs/python.md): pybind11 over the framework, built into
# build/python so `PYTHONPATH=build/python python3 -c "import pdrnav"` works from the build tree.
# A sanitized module cannot be loaded into an unsanitized python (the sanitizer runtime must
# come first): the asan and fuzz presets leave the module and its test out.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "pdrnav: the Python module is left out of a sanitizer build")
  return()
endif()
# Debian's interpreter by default: the target machine has only /usr/bin/python3, and a
# pyenv or venv python3 earlier on PATH would build a module Debian's python cannot import.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
# Debian's pybind11-dev; found after Python3, it uses that interpreter (FindPython mode).
find_package(pybind11 CONFIG REQUIRED)

file(GLOB PDRNAV_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO of the module alone (the framework it links is not LTO-built) and no
# lto-wrapper notes in the build log.
pybind11_add_module(pdrnav_python MODULE NO_EXTRAS ${PDRNAV_PYTHON_SOURCES})
target_link_libraries(pdrnav_python PRIVATE pdrnav::framework)
# The file is pdrnav.cpython-311-<arch>.so: `import pdrnav`. The target keeps another name
# because `pdrnav` is the CLI's.
set_target_properties(pdrnav_python PROPERTIES
  OUTPUT_NAME pdrnav
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# Where Debian's python3 looks (literal lib/: GNUInstallDirs' lib/<multiarch> for /usr is not
# on its path): /usr/lib/python3/dist-packages for a /usr install (Debian's packages),
# <prefix>/lib/python3.11/dist-packages otherwise (its platlib for /usr/local). Python3_SITEARCH
# is absolute and always under /usr/local, whatever the prefix.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_pdrnav_py_dir lib/python3/dist-packages)
else()
  set(_pdrnav_py_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(PDRNAV_INSTALL_PYTHON_DIR ${_pdrnav_py_dir} CACHE STRING
  "Where the pdrnav Python module is installed, relative to the prefix")
install(TARGETS pdrnav_python LIBRARY DESTINATION ${PDRNAV_INSTALL_PYTHON_DIR})
# The shared framework from the installed module: relative, so the install relocates.
if(NOT CMAKE_SKIP_RPATH)
  file(RELATIVE_PATH _pdrnav_py_to_lib
    ${CMAKE_INSTALL_PREFIX}/${PDRNAV_INSTALL_PYTHON_DIR} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
  set_target_properties(pdrnav_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_pdrnav_py_to_lib}")
endif()

if(PDRNAV_BUILD_TESTS)
  # pytest compares with the CLI next to the module; no bytecode or cache in the source tree.
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;PDRNAV_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data;PDRNAV_CONFIG_DIR=${PROJECT_SOURCE_DIR}/config;PDRNAV_CLI=$<TARGET_FILE:pdrnav>")
endif()
