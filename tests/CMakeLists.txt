# The test suite: ctest from the build directory (README).
#   model.*       unit tests of the deal.II-free model (GoogleTest)
#   app/*         application change detectors: tests/app/<name>.prm with the
#                 expected tests/app/<name>[.mpirun=2].output (deal.II pickup),
#                 produced by clbc itself (not validation: see check.*)
#   check.*       physics checks of whole runs against independent values
#   bad_input.*   one test per rejected input: message and non-zero exit
#
# Two suites. The default one (ctest -LE validation, what setup.sh --test
# runs) is the regression suite: every test in it must pass on the slowest
# machine CI gets (2 cores, AVX2 only, 3-4x slower than the machine the
# figures in doc/ are from) under ctest -j2 within half its timeout. The
# paper-size runs carry the label 'validation' (ctest -L validation, run
# before a release: README); each has a smaller case in the default suite
# that checks the same statement where one exists.

find_package(GTest REQUIRED)
file(GLOB CLBC_MODEL_TESTS CONFIGURE_DEPENDS model/*.cc)
add_executable(clbc_model_tests ${CLBC_MODEL_TESTS})
target_link_libraries(clbc_model_tests clbc_model GTest::gtest_main)
target_compile_options(clbc_model_tests PRIVATE ${CLBC_PLAIN_FLAGS})
include(GoogleTest)
gtest_discover_tests(clbc_model_tests TEST_PREFIX "model." DISCOVERY_TIMEOUT 60)

# Debian's python3 carries VTK (python3-vtk9); a pyenv python3 on PATH does not.
find_program(CLBC_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CLBC_PYTHON)
  find_program(CLBC_PYTHON NAMES python3 REQUIRED)
endif()

# Each test gets a TMPDIR of its own: Open MPI makes its session directory
# (ompi.<host>.<uid>) there, and two tests that share it race when ctest runs
# them side by side (one job removes the directory while the other's
# singleton creates its tree: "orte_init failed", open-mpi/ompi#8510).
set(CLBC_TEST_TMP "${CMAKE_BINARY_DIR}/tests-tmp")
function(clbc_private_tmpdir)
  foreach(test ${ARGN})
    string(MAKE_C_IDENTIFIER "${test}" dir)
    file(MAKE_DIRECTORY "${CLBC_TEST_TMP}/${dir}")
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "TMPDIR=${CLBC_TEST_TMP}/${dir}")
  endforeach()
endfunction()

# mpirun as root (CI) needs these.
set(CLBC_MPIEXEC "${DEAL_II_MPIEXEC}")
set(CLBC_MPI_FLAGS --allow-run-as-root --oversubscribe)

# The shared main() of the GoogleTest programs on deal.II and MPI, compiled
# once (11 s of deal.II headers per compile here).
add_library(clbc_mpi_gtest_main OBJECT common/mpi_gtest_main.cc)
target_link_libraries(clbc_mpi_gtest_main clbc_lib GTest::gtest)
deal_ii_setup_target(clbc_mpi_gtest_main)

# A GoogleTest program on deal.II and MPI (with the shared main()), run as
# ctest tests <name> on 1 rank and <name>.mpirun=2 on 2.
function(clbc_add_mpi_gtest name target timeout)
  add_executable(${target} ${ARGN} $<TARGET_OBJECTS:clbc_mpi_gtest_main>)
  target_link_libraries(${target} clbc_lib GTest::gtest)
  deal_ii_setup_target(${target})
  add_test(NAME ${name} COMMAND ${target})
  add_test(NAME ${name}.mpirun=2
    COMMAND ${CLBC_MPIEXEC} ${CLBC_MPI_FLAGS} -np 2 $<TARGET_FILE:${target}>)
  set_tests_properties(${name} ${name}.mpirun=2 PROPERTIES TIMEOUT ${timeout}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  clbc_private_tmpdir(${name} ${name}.mpirun=2)
endfunction()

# the flat serial mesh and its distribution against deal.II's own path
clbc_add_mpi_gtest(mesh.distribution clbc_mesh_tests 120 mesh/test_mesh_distribution.cc)
target_compile_definitions(clbc_mesh_tests PRIVATE CLBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# a mesh split by Gmsh read part by part against the whole file
clbc_add_mpi_gtest(mesh.parts clbc_mesh_part_tests 120 mesh/test_mesh_parts.cc)
target_compile_definitions(clbc_mesh_part_tests PRIVATE CLBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# the crack front, branches and roughness on surfaces laid in by hand
clbc_add_mpi_gtest(fracture.crack_front clbc_fracture_tests 300 fracture/test_crack_front.cc)
# the crack sites (the main crack and the others) and the main crack's speeds
# on bodies opened by hand
clbc_add_mpi_gtest(fracture.crack_sites clbc_crack_site_tests 300 fracture/test_crack_sites.cc)
# the spreading of tractions over cell layers
clbc_add_mpi_gtest(loads.traction_layers clbc_load_tests 300 loads/test_traction_layers.cc)
# the loads' per-step evaluation (once per item where the expression names
# none of x, y, z) against the expressions themselves
clbc_add_mpi_gtest(loads.evaluation clbc_load_evaluation_tests 120 loads/test_load_evaluation.cc)
# nothing non-finite written where a value is defined (CSV, summary.json)
clbc_add_mpi_gtest(io.finite_output clbc_io_tests 60 io/test_finite_output.cc)
# the HDF5 + XDMF field output, each vertex once, read back (1 and 2 ranks)
clbc_add_mpi_gtest(io.node_field_output clbc_node_field_output_tests 60
  io/test_node_field_output.cc)
# the CSV series appended to the file they wrote, written whole at a restart
clbc_add_mpi_gtest(io.csv_series clbc_csv_tests 60 io/test_csv_series.cc)
# the crack scans' gathers of plain arrays (no serialisation)
clbc_add_mpi_gtest(utilities.gather_arrays clbc_gather_tests 60
  utilities/test_gather_arrays.cc)

function(clbc_add_python_test name script)
  add_test(NAME ${name}
    COMMAND ${CLBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            --clbc $<TARGET_FILE:clbc> --mpiexec ${CLBC_MPIEXEC}
            --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  clbc_private_tmpdir(${name})
endfunction()

# A paper-size run: label 'validation', out of the default suite; its
# timeout for the slow machine (3-4x this one's time) under ctest -j2.
function(clbc_add_validation_test name timeout script)
  clbc_add_python_test(${name} ${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS validation TIMEOUT ${timeout})
endfunction()

add_subdirectory(app)

clbc_add_python_test(check.calibration_spec_mesh checks/check_calibration.py)
clbc_add_python_test(check.mpi_matches_serial checks/check_mpi.py)
clbc_add_python_test(check.newton_quadratic checks/check_newton.py)
clbc_add_python_test(check.vtu_output checks/check_vtu.py)
clbc_add_python_test(check.xdmf_output checks/check_xdmf_output.py)
clbc_add_python_test(check.stress_strain_case_I checks/check_stress_strain.py)
clbc_add_python_test(check.command_line checks/check_command_line.py)

# One ctest test per rejected input (cases listed in the script).
execute_process(COMMAND ${CLBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check_bad_input.py --list
  OUTPUT_VARIABLE CLBC_BAD_INPUT_CASES OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" CLBC_BAD_INPUT_CASES "${CLBC_BAD_INPUT_CASES}")
foreach(case ${CLBC_BAD_INPUT_CASES})
  clbc_add_python_test(bad_input.${case} bad_input/check_bad_input.py --case ${case})
endforeach()

# refused restarts and checkpoints that cannot be written (cases listed in the script)
execute_process(COMMAND ${CLBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check_bad_checkpoint.py --list
  OUTPUT_VARIABLE CLBC_BAD_CHECKPOINT_CASES OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" CLBC_BAD_CHECKPOINT_CASES "${CLBC_BAD_CHECKPOINT_CASES}")
foreach(case ${CLBC_BAD_CHECKPOINT_CASES})
  clbc_add_python_test(bad_input.${case} bad_input/check_bad_checkpoint.py --case ${case})
endforeach()

# an error on one rank alone ends the job (cases listed in the script)
execute_process(COMMAND ${CLBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check_rank_local_error.py --list
  OUTPUT_VARIABLE CLBC_RANK_LOCAL_CASES OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" CLBC_RANK_LOCAL_CASES "${CLBC_RANK_LOCAL_CASES}")
foreach(case ${CLBC_RANK_LOCAL_CASES})
  clbc_add_python_test(bad_input.${case} bad_input/check_rank_local_error.py --case ${case})
endforeach()

# doc/parameters.md is generated from the declarations: it must be current.
add_test(NAME doc.parameter_reference_is_current
  COMMAND ${CLBC_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/make_parameter_reference.py
          --clbc $<TARGET_FILE:clbc> --check)

# corrupted Gmsh files, a fixed-seed corpus
clbc_add_python_test(bad_input.corrupt_msh_corpus bad_input/check_corrupt_msh.py)

# explicit dynamics
clbc_add_python_test(check.bar_wave_speed checks/check_bar_wave_speed.py)
clbc_add_python_test(check.load_ramp checks/check_load_ramp.py)
clbc_add_python_test(check.free_vibration_energy checks/check_free_vibration_energy.py)
clbc_add_python_test(check.energy_balance checks/check_energy_balance.py)
clbc_add_python_test(check.mpi_dynamics checks/check_mpi_dynamics.py)
clbc_add_python_test(check.series_precision checks/check_series_precision.py)
# ns_per_cell_step of a few steps with VTU output at each: positive, holds the
# forces
clbc_add_python_test(check.summary_timings checks/check_summary_timings.py)
clbc_add_python_test(check.stopped_run_energy checks/check_stopped_run_energy.py)
clbc_add_python_test(check.block_collision checks/check_block_collision.py)
clbc_add_python_test(check.fracture_objectivity checks/check_fracture_objectivity.py)
clbc_add_python_test(check.fracture_strength checks/check_fracture_strength.py)
clbc_add_python_test(check.beam_crack_band checks/check_beam_crack_band.py)
clbc_add_python_test(check.size_effect checks/check_size_effect.py)
clbc_add_python_test(check.checkpoint_restart checks/check_checkpoint_restart.py --part bitwise)
clbc_add_python_test(check.checkpoint_restart_ranks checks/check_checkpoint_restart.py --part ranks)
clbc_add_python_test(check.checkpoint_restart_signals checks/check_checkpoint_restart.py --part signals)
clbc_add_python_test(check.stop_signals checks/check_stop_signals.py)
clbc_add_python_test(check.load_start checks/check_load_start.py)
clbc_add_python_test(check.study_driver checks/check_study.py)
clbc_add_python_test(check.beam_impact checks/check_beam_impact.py)
# the reduced path (single-precision reference cosines, explicit dynamics
# only) within the same tolerances: the beam under impact
clbc_add_python_test(check.beam_impact.single_cosines checks/check_beam_impact.py
  --set "Potential/Reference cosine precision=single")
set_tests_properties(check.beam_impact.single_cosines PROPERTIES TIMEOUT 1200)
# three runs of the coarse beam: about 30 s on this idle 2-core machine
# (doc/validation/beam.md), 232 s measured beside two other sessions' builds
# and tests (load 7); 1200 s keeps the slow machine under -j2 within half
# even if a quarter of that is this machine's time (doc/testing.md)
set_tests_properties(check.beam_impact PROPERTIES TIMEOUT 1200)
# the start window at the paper's mesh size (validation), and with the
# paper's cells at the notch tip on the coarse mesh
clbc_add_validation_test(check.beam_initiation 3600 checks/check_beam_initiation.py --mesh paper)
clbc_add_python_test(check.beam_initiation_tip_cells checks/check_beam_initiation.py --mesh coarse)
clbc_add_python_test(check.slab_branching checks/check_slab_branching.py --part paper)
clbc_add_python_test(check.slab_traction_layers checks/check_slab_branching.py --part layers)
# the watch through the H = 20 mm slab's fragment collisions to 120 us (paper mesh)
clbc_add_validation_test(check.slab_collisions 3600 checks/check_slab_collisions.py)
clbc_add_validation_test(check.beam_objectivity 3600 checks/check_beam_objectivity.py)
# the paper's mesh (validation) and a coarser one (no hackle there: the script says why)
clbc_add_validation_test(check.mirror_mist_hackle 3600 checks/check_mirror_mist_hackle.py --mesh paper)
clbc_add_python_test(check.mirror_mist_hackle_coarse checks/check_mirror_mist_hackle.py --mesh coarse)

# the LAMMPS data of the peer benchmark (benchmarks/peer; LAMMPS itself is not
# needed)
add_executable(clbc_peer_tests peer/test_lammps_data.cc
  ${CMAKE_SOURCE_DIR}/benchmarks/peer/lammps_data.cc)
target_include_directories(clbc_peer_tests PRIVATE ${CMAKE_SOURCE_DIR}/benchmarks)
target_link_libraries(clbc_peer_tests clbc_model GTest::gtest_main)
target_compile_options(clbc_peer_tests PRIVATE ${CLBC_PLAIN_FLAGS})
gtest_discover_tests(clbc_peer_tests TEST_PREFIX "peer." DISCOVERY_TIMEOUT 60)

# the observers of a dynamic run, each alone on hand-made states
clbc_add_mpi_gtest(problems.run_observers clbc_observer_tests 300 problems/test_run_observers.cc)
