cmake_minimum_required(VERSION 3.16)
project(icedem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ICEDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ICEDEM_ENABLE_MPI "MPI domain decomposition (icedem run under mpirun: one slab per rank)" OFF)
option(ICEDEM_WERROR "Treat the warnings of icedem's own code as errors (CI)" OFF)
option(ICEDEM_STATE_FP32 "Store the incremental bond and contact state (shear, bending, twist, tangential histories) in FP32; all arithmetic stays FP64" OFF)
if(ICEDEM_STATE_FP32)
  add_compile_definitions(ICEDEM_STATE_FP32=1)
endif()
option(ICEDEM_NATIVE "CPU builds: compile the step's kernels for this machine's processor (-march=native), without fusing a*b+c into one rounding (-ffp-contract=off), so the results stay the portable build's bit for bit" OFF)
# sqrt without the errno branch (the code never relies on errno from math functions).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
# Warnings for icedem's own targets (its sources and kernels; the dependencies' headers come in
# as system headers). nvcc_wrapper hands these flags to the host compiler.
add_library(icedem_warnings INTERFACE)
target_compile_options(icedem_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
if(ICEDEM_WERROR)
  target_compile_options(icedem_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()

# Kokkos: an installed one, one named by -DKokkos_ROOT, or the one tools/setup.sh built.
if(NOT Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT})
  list(APPEND CMAKE_PREFIX_PATH ${CMAKE_CURRENT_SOURCE_DIR}/.cache/kokkos-openmp)
endif()
find_package(Kokkos REQUIRED)
message(STATUS "icedem: Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}")
kokkos_check(DEVICES OpenMP RETURN_VALUE icedem_has_openmp)
set(ICEDEM_CUDA OFF)
if(Kokkos_ENABLE_CUDA)
  set(ICEDEM_CUDA ON)
  # nvcc's front end warns (#20012, a __host__ __device__ annotation on a defaulted function)
  # about Eigen's headers alone; the CI build fails on any other warning it prints.
  target_compile_options(icedem_warnings INTERFACE "SHELL:-Xcudafe --diag_suppress=20012")
endif()

if(ICEDEM_NATIVE)
  if(ICEDEM_CUDA)
    message(FATAL_ERROR "ICEDEM_NATIVE is for CPU builds (the host code of a CUDA build is not the step's)")
  endif()
  # The step's kernels only (the files that instantiate them): the host code around them, Eigen's
  # structure dynamics among it, keeps the portable build's vector width and so its sums' order.
  set_source_files_properties(src/sim/Simulation.cpp src/sim/Distributed.cpp src/sim/MemoryWatch.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=native;-ffp-contract=off")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(HDF5_USE_STATIC_LIBRARIES ON)
find_package(HDF5 REQUIRED COMPONENTS C)
# toml++ is used header-only, so the binary does not depend on its shared library.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
find_package(CLI11 REQUIRED)

# Files that include toml++ or CLI11 and no Kokkos header: compiled by the host compiler.
function(icedem_host_only)
  if(ICEDEM_CUDA)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "--host-only")
  endif()
endfunction()

add_library(icedem_config STATIC src/config/CaseFile.cpp src/io/LoadsFile.cpp src/io/SnapshotsFile.cpp src/io/Checkpoint.cpp
  src/io/TextFile.cpp)
target_include_directories(icedem_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(icedem_config PRIVATE ${TOMLPP_INCLUDE_DIR})
target_compile_definitions(icedem_config PRIVATE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1)
target_include_directories(icedem_config PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(icedem_config PUBLIC ${HDF5_C_LIBRARIES})
target_link_libraries(icedem_config PRIVATE icedem_warnings)
icedem_host_only(src/config/CaseFile.cpp src/io/LoadsFile.cpp src/io/SnapshotsFile.cpp src/io/Checkpoint.cpp
  src/io/TextFile.cpp)

add_library(icedem_parallel STATIC src/parallel/Comm.cpp)
target_include_directories(icedem_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icedem_parallel PRIVATE icedem_warnings)
icedem_host_only(src/parallel/Comm.cpp)
if(ICEDEM_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(icedem_parallel PUBLIC MPI::MPI_C)
  target_compile_definitions(icedem_parallel PUBLIC ICEDEM_HAVE_MPI=1)
  message(STATUS "icedem: MPI ${MPI_C_VERSION} (domain decomposition on)")
endif()

add_library(icedem_core STATIC
  src/sim/Simulation.cpp
  src/sim/Distributed.cpp
  src/sim/MemoryWatch.cpp
  src/sim/QueueMark.cpp
  src/geometry/Builders.cpp
  src/physics/CaseLaws.cpp
  src/analysis/ThreePointBending.cpp
  src/analysis/LoadAnalysis.cpp
  src/analysis/Iso19906.cpp
  src/structure/StructureModel.cpp
  src/run/Batch.cpp
  src/run/CaseRun.cpp
  src/run/Driver.cpp
  src/run/LoadRecords.cpp
  src/run/Outputs.cpp
  src/run/RunInputs.cpp
  src/run/RunCases.cpp
  src/run/RunCheckpoint.cpp
  src/run/Stages.cpp
  src/run/Sweep.cpp
  src/run/Summary.cpp
  src/app/RunCommand.cpp
  src/app/AnalyzeCommand.cpp
  src/app/InfoCommand.cpp
  src/app/BenchCommand.cpp
  src/app/IsoCommand.cpp
  src/app/SweepCommand.cpp)
target_include_directories(icedem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icedem_core PUBLIC Kokkos::kokkos icedem_config icedem_parallel Eigen3::Eigen)
target_link_libraries(icedem_core PRIVATE icedem_warnings)

add_executable(icedem src/app/main.cpp)
target_link_libraries(icedem PRIVATE icedem_core CLI11::CLI11 icedem_warnings)
icedem_host_only(src/app/main.cpp)
icedem_host_only(src/analysis/Iso19906.cpp src/app/IsoCommand.cpp)

if(ICEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
