cmake_minimum_required(VERSION 3.18)
project(otmesh LANGUAGES CXX)

option(OTMESH_OPENMP "Parallelise the kernels with OpenMP" ON)
option(OTMESH_NATIVE "Compile with -march=native (local builds only)" OFF)
option(OTMESH_BUILD_PYTHON "Build the pybind11 module otmesh._core" ON)
option(OTMESH_BUILD_BENCH "Build the C++ benchmark executable" OFF)
option(OTMESH_INSTALL_BENCH "Install the benchmark executable into the wheel's scripts" OFF)
option(OTMESH_BUILD_TESTS "Build the C++ tests (ctest)" OFF)
option(OTMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (C++ tests only)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python COMPONENTS Interpreter Development.Module)

# Eigen from the PyPI package cmeel-eigen (build-time only); a system Eigen is a fallback.
set(cmeel_prefix "")
if(Python_EXECUTABLE)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
            "import importlib.metadata as m; print(m.distribution('cmeel-eigen').locate_file('cmeel.prefix'))"
    OUTPUT_VARIABLE cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
find_package(Eigen3 3.4 CONFIG REQUIRED HINTS "${cmeel_prefix}")

add_library(otmesh_core STATIC
  cpp/src/vector.cpp
  cpp/src/grid.cpp
  cpp/src/layout.cpp
  cpp/src/density.cpp
  cpp/src/seam.cpp
  cpp/src/interpolate.cpp
  cpp/src/geometry.cpp
  cpp/src/stencil.cpp
  cpp/src/smoother.cpp
  cpp/src/transfer.cpp
  cpp/src/multigrid.cpp
  cpp/src/krylov.cpp
  cpp/src/ma_discretization.cpp
  cpp/src/monge_ampere.cpp
  cpp/src/profile.cpp
  cpp/src/chebyshev.cpp
  cpp/src/cumulative.cpp
  cpp/src/radial.cpp
  cpp/src/pma.cpp
  cpp/src/scalar_flux.cpp
  cpp/src/finite_volume.cpp)
target_include_directories(otmesh_core PUBLIC cpp/include)
target_link_libraries(otmesh_core PUBLIC Eigen3::Eigen)
set_target_properties(otmesh_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(otmesh_core PUBLIC EIGEN_DONT_PARALLELIZE)
if(NOT MSVC)
  target_compile_options(otmesh_core PRIVATE -Wall -Wextra)
endif()
if(OTMESH_SANITIZE)
  target_compile_options(otmesh_core PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                            -fno-omit-frame-pointer)
  target_link_options(otmesh_core PUBLIC -fsanitize=address,undefined)
  target_compile_definitions(otmesh_core PUBLIC OTMESH_NO_CLONES)  # ifunc resolvers run before ASan
endif()
if(OTMESH_NATIVE)
  target_compile_options(otmesh_core PUBLIC -march=native)
endif()
if(OTMESH_OPENMP)
  find_package(OpenMP)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(otmesh_core PUBLIC OpenMP::OpenMP_CXX)
  endif()
endif()

if(OTMESH_BUILD_PYTHON AND Python_FOUND)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                  OUTPUT_VARIABLE pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  find_package(pybind11 CONFIG REQUIRED HINTS "${pybind11_dir}")
  pybind11_add_module(_core
    cpp/bindings/module.cpp
    cpp/bindings/bind_grid.cpp
    cpp/bindings/bind_density.cpp
    cpp/bindings/bind_solver.cpp
    cpp/bindings/bind_geometry.cpp
    cpp/bindings/bind_exact.cpp
    cpp/bindings/bind_moving.cpp)
  target_link_libraries(_core PRIVATE otmesh_core)
  install(TARGETS _core LIBRARY DESTINATION otmesh)
endif()

if(OTMESH_BUILD_TESTS)
  enable_testing()
  add_executable(otmesh-core-tests cpp/tests/core_tests.cpp)
  target_link_libraries(otmesh-core-tests PRIVATE otmesh_core)
  add_test(NAME core COMMAND otmesh-core-tests)
endif()

if(OTMESH_BUILD_BENCH)
  add_executable(otmesh-bench bench/bench_solve.cpp)
  target_link_libraries(otmesh-bench PRIVATE otmesh_core)
  if(OTMESH_INSTALL_BENCH AND DEFINED SKBUILD_SCRIPTS_DIR)
    install(TARGETS otmesh-bench RUNTIME DESTINATION "${SKBUILD_SCRIPTS_DIR}")
  endif()
endif()
