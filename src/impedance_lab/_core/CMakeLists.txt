# The compiled engine of impedance_lab, built by scikit-build-core (see pyproject.toml).
# Pinocchio comes from the pin wheel: its CMake files (site-packages/cmeel.prefix/lib/cmake)
# export the compile definitions the library was built with; Eigen from cmeel-eigen.
cmake_minimum_required(VERSION 3.18...3.31)
project(impedance_lab_engine LANGUAGES NONE)

include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(FATAL_ERROR
    "impedance_lab: no C++ compiler found. Its compiled engine needs a C++17 compiler "
    "(g++ >= 9 or clang >= 10), e.g. 'apt-get install g++' on Debian/Ubuntu, then run pip again.")
endif()
enable_language(CXX)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 9)
  message(FATAL_ERROR "impedance_lab: g++ ${CMAKE_CXX_COMPILER_VERSION} is too old; C++17 needs g++ >= 9.")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)

# The cmeel prefix of the build environment's site-packages (pin, cmeel-eigen, boost, coal).
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import os, sys; print(next((p for p in (os.path.join(d, 'cmeel.prefix') for d in sys.path) if os.path.isdir(os.path.join(p, 'lib', 'cmake', 'pinocchio'))), ''), end='')"
  OUTPUT_VARIABLE CMEEL_PREFIX)
if(NOT CMEEL_PREFIX)
  message(FATAL_ERROR "impedance_lab: Pinocchio's CMake files (cmeel.prefix/lib/cmake/pinocchio) "
                      "are not on the build's Python path; the build needs the pin wheel, which "
                      "pip installs from pyproject.toml's build requirements.")
endif()
list(PREPEND CMAKE_PREFIX_PATH "${CMEEL_PREFIX}")
find_package(pinocchio 4.1 REQUIRED CONFIG)

execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

# No -march=native: Eigen's alignment must match the pin library's (boost::bad_get otherwise).
# One translation unit per law and per binding submodule (Pinocchio's templates stay in the
# robot's three units), so that both cores work and a law's edit rebuilds one file.
file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp")
nanobind_add_module(_engine NB_STATIC NOMINSIZE ${ENGINE_SOURCES})
target_include_directories(_engine PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(_engine PRIVATE pinocchio::pinocchio_default)
target_compile_options(_engine PRIVATE -O2)
# Find libpinocchio_default.so in the runtime environment's pin wheel, next to this package.
set_target_properties(_engine PROPERTIES INSTALL_RPATH "$ORIGIN/../cmeel.prefix/lib")
install(TARGETS _engine LIBRARY DESTINATION impedance_lab)

# The shipped configs and URDFs travel inside the package (impedance_lab/_data).
set(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../..")
install(DIRECTORY "${ROOT}/configs/" DESTINATION impedance_lab/_data/configs)
install(DIRECTORY "${ROOT}/urdf/" DESTINATION impedance_lab/_data/urdf)
