cmake_minimum_required(VERSION 3.16)

# Programs are built in Release unless asked otherwise (deal.II would pick Debug).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(clbc VERSION 0.1.0 LANGUAGES CXX)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(CLBC_NATIVE "Compile for this machine's CPU (-march=native)" ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Program version and git revision for summary.json, refreshed at every build.
add_custom_target(clbc_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/include/clbc/version.h
          -DDIFF_OUTPUT=${CMAKE_BINARY_DIR}/include/clbc/source_diff.h
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/include/clbc/version.h
             ${CMAKE_BINARY_DIR}/include/clbc/source_diff.h
  COMMENT "git revision")

# deal.II empties CMAKE_CXX_FLAGS_RELEASE and brings its own flags only to the
# targets it sets up: the plain C++ targets get theirs here.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(CLBC_PLAIN_FLAGS -O0 -g)
else()
  set(CLBC_PLAIN_FLAGS -O3 -DNDEBUG)
endif()

# The model: physics without deal.II, small and fast to compile.
file(GLOB CLBC_MODEL_SOURCES CONFIGURE_DEPENDS source/model/*.cc)
add_library(clbc_model STATIC ${CLBC_MODEL_SOURCES})
target_include_directories(clbc_model PUBLIC include)
target_compile_features(clbc_model PUBLIC cxx_std_17)
set_target_properties(clbc_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CLBC_NATIVE)
  target_compile_options(clbc_model PUBLIC -march=native)
endif()
# '#pragma omp simd' in the force loop (no OpenMP runtime); errno-free math
# lets sqrt and friends inline (results are unchanged).
target_compile_options(clbc_model PUBLIC -fopenmp-simd -fno-math-errno)
# glibc's vector math (libmvec) for the force loop's exponentials
find_library(CLBC_LIBMVEC mvec)
if(CLBC_LIBMVEC)
  target_compile_definitions(clbc_model PRIVATE CLBC_HAVE_LIBMVEC)
  target_link_libraries(clbc_model PUBLIC ${CLBC_LIBMVEC})
endif()
target_compile_options(clbc_model PRIVATE -Wall -Wextra ${CLBC_PLAIN_FLAGS})

# The deal.II layer: mesh, lattice, solvers, problems, io.
file(GLOB CLBC_SOURCES CONFIGURE_DEPENDS
  source/mesh/*.cc source/lattice/*.cc source/loads/*.cc source/solvers/*.cc source/fracture/*.cc
  source/problems/*.cc source/io/*.cc source/app/*.cc source/utilities/*.cc)
add_library(clbc_lib STATIC ${CLBC_SOURCES})
target_include_directories(clbc_lib PUBLIC include ${CMAKE_BINARY_DIR}/include)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(clbc_lib clbc_model nlohmann_json::nlohmann_json)
add_dependencies(clbc_lib clbc_version)
deal_ii_setup_target(clbc_lib)
# the force loop and the cell kernel are instantiated here: give them -O3
set_source_files_properties(source/lattice/lattice.cc PROPERTIES COMPILE_OPTIONS "-O3")
# Parsing deal.II's headers is half or more of each file's compile time here
# (a file that includes only <deal.II/base/point.h> takes 8.6 s, a typical
# file of this layer 14 s): the layer is compiled in batches of 8 files, one
# parse of the headers each (CMake's unity build; -DCLBC_UNITY_BUILD=OFF for
# one object per file, e.g. while editing one file often). Files of the
# layer therefore keep their file-local names distinct.
option(CLBC_UNITY_BUILD "Compile the deal.II layer in batches of 8 files" ON)
if(CLBC_UNITY_BUILD)
  set_target_properties(clbc_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # the two files with flags of their own are built alone
  set_source_files_properties(source/lattice/lattice.cc source/utilities/build_info.cc
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
# the build type in the build string a checkpoint records
set_source_files_properties(source/utilities/build_info.cc PROPERTIES
  COMPILE_DEFINITIONS "CLBC_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

add_executable(clbc applications/clbc/main.cc)
target_link_libraries(clbc clbc_lib)
deal_ii_setup_target(clbc)

enable_testing()
add_subdirectory(tests)

option(CLBC_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
if(CLBC_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
