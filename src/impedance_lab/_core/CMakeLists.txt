# The compiled engine of impedance_lab, built by scikit-build-core (see pyproject.toml).
# Pinocchio comes from the libpinocchio wheel (pin's C++ library): its CMake files (site-packages/cmeel.prefix/lib/cmake)
# export the compile definitions the library was built with; Eigen from cmeel-eigen.
#
# Build cost (docs/getting-started.md, "The build"; benchmarks/bench_build.py measures it):
# - Pinocchio's algorithms are not compiled here: the pin library ships them explicitly
#   instantiated for double, options 0 and the default joint collection
#   (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION, which pinocchio::pinocchio_default exports, makes
#   its headers declare them `extern template`); src/robot*.cpp call exactly those
#   instantiations and nothing else of Pinocchio's. The ones Pinocchio defines `inline` (the
#   frame placement and Jacobians, the joint torque regressor), which g++ would instantiate
#   again despite the `extern template`, are declared without their headers' definitions in
#   src/pinocchio_instantiated.hpp; integrate/difference take the VectorXd arguments the
#   library instantiates.
# - The bindings' unit is compiled at -O1 (it runs once per object built, not per step).
# - The engine's own sources are compiled as a few unity groups (one translation unit per
#   group, the groups in parallel), so that Eigen's headers are parsed and its kernels
#   (products, LU, SVD) are instantiated once per group instead of once per source file.
#   -DIMPEDANCE_LAB_UNITY=OFF compiles one unit per source file (for a law's quick edit loop).
# - nanobind's own library is one unit (its nb_combined.cpp).
# - A fresh build environment (pip's build isolation) reuses the module built last in this
#   build directory when nothing that goes into it changed (see "Reuse" below).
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
option(IMPEDANCE_LAB_UNITY "Compile the engine's sources in a few unity groups" ON)
option(IMPEDANCE_LAB_REUSE "Reuse the module built last when its inputs are unchanged" ON)

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)

# The cmeel prefix of the build environment's site-packages (pin, cmeel-eigen, boost, coal).
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import os, sys; print(next((p for p in (os.path.join(d, 'cmeel.prefix') for d in sys.path) if os.path.isdir(os.path.join(p, 'lib', 'cmake', 'pinocchio'))), ''), end='')"
  OUTPUT_VARIABLE CMEEL_PREFIX)
if(NOT CMEEL_PREFIX)
  message(FATAL_ERROR "impedance_lab: Pinocchio's CMake files (cmeel.prefix/lib/cmake/pinocchio) "
                      "are not on the build's Python path; the build needs the libpinocchio "
                      "wheel, which pip installs from pyproject.toml's build requirements.")
endif()

file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp")
file(GLOB_RECURSE ENGINE_HEADERS CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp" "${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.hpp")

# ---- Reuse -------------------------------------------------------------------------------
# pip's build isolation installs the build requirements into a new temporary folder for every
# `pip install .`: every dependency path CMake saw changes and every header is newer than the
# objects, so Ninja would compile everything again. Instead, the module built last is kept in
# this build directory (reuse/<key>/) under a key of everything it is made of: the engine's
# sources and this file, the build requirements' files (their wheels' RECORD hashes, which do
# not depend on where pip put them: cmake/dependency_key.py), the compiler, the flags and the
# Python ABI. A configure that finds the key installs that module as it is, without compiling.
# ---- MuJoCo's headers (optional) ---------------------------------------------------------
# With the mujoco wheel in the build environment, src/mujoco/mujoco_plant.cpp is compiled with
# its headers, and the compiled engine drives MuJoCo's plant (simulation.plant: mujoco). The
# engine does not link against MuJoCo: at run time it takes MuJoCo's functions from the
# libmujoco that Python's mujoco package has loaded. Without the wheel, the engine builds as
# before and MuJoCo's plant runs the Python loop (the run's meta says why).
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import os, mujoco; print(os.path.join(os.path.dirname(mujoco.__file__), 'include'), end='')"
  OUTPUT_VARIABLE MUJOCO_INCLUDE RESULT_VARIABLE MUJOCO_RC ERROR_QUIET)
set(MUJOCO_HEADERS_KEY "none")
if(MUJOCO_RC EQUAL 0 AND EXISTS "${MUJOCO_INCLUDE}/mujoco/mujoco.h")
  file(GLOB MUJOCO_HEADER_FILES "${MUJOCO_INCLUDE}/mujoco/*.h")
  list(SORT MUJOCO_HEADER_FILES)
  set(MUJOCO_HEADERS_KEY "")
  foreach(f IN LISTS MUJOCO_HEADER_FILES)
    file(SHA256 "${f}" h)
    string(APPEND MUJOCO_HEADERS_KEY "${h}")
  endforeach()
  message(STATUS "impedance_lab: MuJoCo's headers from ${MUJOCO_INCLUDE}: the engine drives MuJoCo's plant")
else()
  set(MUJOCO_INCLUDE "")
  message(STATUS "impedance_lab: no mujoco wheel in the build environment: MuJoCo's plant will run the Python loop")
endif()

execute_process(
  COMMAND "${Python_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/dependency_key.py"
  OUTPUT_VARIABLE DEPENDENCY_KEY RESULT_VARIABLE DEPENDENCY_KEY_RC)
set(REUSE_INPUTS "${DEPENDENCY_KEY}|${DEPENDENCY_KEY_RC}|${CMAKE_CXX_COMPILER}|"
                 "${CMAKE_CXX_COMPILER_ID}|${CMAKE_CXX_COMPILER_VERSION}|${CMAKE_BUILD_TYPE}|"
                 "${CMAKE_CXX_FLAGS}|${CMAKE_CXX_FLAGS_${CMAKE_BUILD_TYPE}}|"
                 "${CMAKE_SHARED_LINKER_FLAGS}|${CMAKE_MODULE_LINKER_FLAGS}|"
                 "${Python_VERSION}|${Python_SOABI}|${IMPEDANCE_LAB_UNITY}|mujoco=${MUJOCO_HEADERS_KEY}")
list(SORT ENGINE_SOURCES)
list(SORT ENGINE_HEADERS)
foreach(f IN LISTS ENGINE_SOURCES ENGINE_HEADERS ITEMS "${CMAKE_CURRENT_LIST_FILE}"
        "${CMAKE_CURRENT_SOURCE_DIR}/cmake/dependency_key.py")
  file(SHA256 "${f}" h)
  file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${f}")
  string(APPEND REUSE_INPUTS "|${rel}=${h}")
endforeach()
string(SHA256 REUSE_KEY "${REUSE_INPUTS}")
set(REUSE_DIR "${CMAKE_BINARY_DIR}/reuse")
file(GLOB REUSED "${REUSE_DIR}/${REUSE_KEY}/_engine*")
if(IMPEDANCE_LAB_REUSE AND DEPENDENCY_KEY AND REUSED)
  message(STATUS "impedance_lab: the engine's sources, build requirements and compiler are "
                 "those of the module built last; installing it without compiling (${REUSED})")
  install(FILES ${REUSED} DESTINATION impedance_lab
          PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                      WORLD_READ WORLD_EXECUTE)
else()
  list(PREPEND CMAKE_PREFIX_PATH "${CMEEL_PREFIX}")
  find_package(pinocchio 4.1 REQUIRED CONFIG)

  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)

  # No -march=native: Eigen's alignment must match the pin library's (boost::bad_get otherwise).
  # The bindings' sources come last. Where two units emit the same inline function, the
  # linker keeps the first unit's copy; with this order CMake links the bindings' (-O1) unit
  # after the laws' and stages' units (before the loop's, which shares only a few helpers
  # with it: copies of a Log, shared_ptr's release). benchmarks/bench_paper.py's per-step
  # figures of this build did not drop (docs/getting-started.md, "The build").
  set(LINK_ORDER ${ENGINE_SOURCES})
  list(FILTER LINK_ORDER EXCLUDE REGEX "/bindings/")
  set(BINDING_SOURCES ${ENGINE_SOURCES})
  list(FILTER BINDING_SOURCES INCLUDE REGEX "/bindings/")
  nanobind_add_module(_engine NB_STATIC NOMINSIZE ${LINK_ORDER} ${BINDING_SOURCES})
  target_include_directories(_engine PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(_engine PRIVATE pinocchio::pinocchio_default)
  target_compile_options(_engine PRIVATE -O2)
  if(MUJOCO_INCLUDE)  # its own unit (a unit with its own include path is never merged)
    set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/src/mujoco/mujoco_plant.cpp"
      PROPERTIES INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE}" COMPILE_DEFINITIONS IMPEDANCE_LAB_MUJOCO)
    target_link_libraries(_engine PRIVATE ${CMAKE_DL_LIBS})
  endif()
  # nanobind's library as the single unit it ships for that (same flags as its sources).
  if(TARGET nanobind-static AND EXISTS "${NB_DIR}/src/nb_combined.cpp")
    set_property(TARGET nanobind-static PROPERTY SOURCES "${NB_DIR}/src/nb_combined.cpp")
  endif()
  if(IMPEDANCE_LAB_UNITY)
    # Pinocchio's headers cost most of a unit's time to parse whatever it calls (the
    # algorithms are the pin library's): src/robot*.cpp are one unit. The laws, the stages
    # and the loop are one more (Eigen's headers parsed and its products, LU and SVD
    # instantiated once for all three: 38 CPU-s against 42 as three units), the bindings one.
    set(S "${CMAKE_CURRENT_SOURCE_DIR}/src")
    set(B "${CMAKE_CURRENT_SOURCE_DIR}/bindings")
    set_target_properties(_engine PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    file(GLOB LAWS CONFIGURE_DEPENDS "${S}/controllers/*.cpp")
    file(GLOB STAGES CONFIGURE_DEPENDS "${S}/sensors/*.cpp" "${S}/actuators/*.cpp"
         "${S}/contact/*.cpp" "${S}/profiles/*.cpp" "${S}/plant/*.cpp")
    set_source_files_properties(${LAWS} "${S}/redundancy.cpp" PROPERTIES UNITY_GROUP engine)
    set_source_files_properties(${STAGES} "${S}/plant.cpp" PROPERTIES UNITY_GROUP engine)
    set_source_files_properties("${S}/loop.cpp" "${S}/outer_loop.cpp" PROPERTIES UNITY_GROUP engine)
    file(GLOB ROBOT CONFIGURE_DEPENDS "${S}/robot*.cpp")
    set_source_files_properties(${ROBOT} PROPERTIES UNITY_GROUP robot)
    file(GLOB BINDINGS CONFIGURE_DEPENDS "${B}/*.cpp")
    set_source_files_properties(${BINDINGS} PROPERTIES UNITY_GROUP bindings)
    # The bindings run once per object built from Python, not inside the C++ laws' loop (a
    # Python controller hosted in it calls back through them, but its own Python call is the
    # cost): -O1 halves their compile (nanobind's casters and wrappers for every method), and
    # benchmarks/bench_paper.py's per-step figures, hosted controller included, did not drop.
    # (A per-source option would take a file out of its unity group, so it is set on the
    # group's generated unit.)
    set_source_files_properties(
      "${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/_engine.dir/Unity/unity_bindings_cxx.cxx"
      PROPERTIES COMPILE_OPTIONS -O1)
  endif()
  # The module carries its install RPATH from the start, so that the file built here is the
  # file installed (and reused): libpinocchio_default.so is found in the runtime
  # environment's libpinocchio wheel (pin's dependency), next to this package.
  set_target_properties(_engine PROPERTIES INSTALL_RPATH "$ORIGIN/../cmeel.prefix/lib"
                                           BUILD_WITH_INSTALL_RPATH ON)
  if(IMPEDANCE_LAB_REUSE AND DEPENDENCY_KEY)
    # After nanobind's strip (its POST_BUILD step comes first): keep this build, only this one.
    add_custom_command(TARGET _engine POST_BUILD
      COMMAND "${CMAKE_COMMAND}" -E rm -rf "${REUSE_DIR}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${REUSE_DIR}/${REUSE_KEY}"
      COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE:_engine>" "${REUSE_DIR}/${REUSE_KEY}/"
      VERBATIM)
  endif()
  install(TARGETS _engine LIBRARY DESTINATION impedance_lab)
endif()

# The shipped configs and URDFs travel inside the package (impedance_lab/_data).
set(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../..")
install(DIRECTORY "${ROOT}/configs/" DESTINATION impedance_lab/_data/configs)
install(DIRECTORY "${ROOT}/urdf/" DESTINATION impedance_lab/_data/urdf)
