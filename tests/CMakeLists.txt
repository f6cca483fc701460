find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(rths_tests
  main.cpp
  ${CMAKE_SOURCE_DIR}/src/io/fletcher32.cpp
  test_structure_case.cpp
  test_ground_motion.cpp
  test_reference_response.cpp
  test_huge_page_allocator.cpp
  test_hdf5_chunks.cpp
  test_plant.cpp
  test_sensor_noise.cpp
  test_rk4.cpp
  test_criteria.cpp
  test_converters_tustin.cpp
  test_pi_p.cpp
  test_smc.cpp
  test_simulation.cpp
  test_validation.cpp
  test_history.cpp
  test_cli.cpp
  test_study.cpp
  test_sampler.cpp
  test_statistics.cpp
  test_campaign.cpp
  test_campaign_cli.cpp
  test_plugins.cpp
  test_shards.cpp
  test_sensitivity.cpp
  test_reliability.cpp
  test_failure_probability.cpp
  test_reliability_study.cpp
  test_registry.cpp
  test_runner_faults.cpp
  test_batch.cpp
  test_batch_campaign.cpp
  test_tune.cpp
  test_lane_math.cpp
  test_mat_file_check.cpp
  test_tables.cpp
  test_blocks.cpp
  test_plant_parameters.cpp
  test_design_file.cpp
  test_numerics_version.cpp
  test_stability.cpp
)
target_link_libraries(rths_tests PRIVATE rths_core Catch2::Catch2 TBB::tbb PkgConfig::MATIO)
target_include_directories(rths_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
# The tests of internal parts (the batched kernel's noise cache) include their headers from src/.
target_include_directories(rths_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(rths_tests PRIVATE ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)
target_compile_options(rths_tests PRIVATE ${RTHS_WARNINGS})
target_compile_definitions(rths_tests PRIVATE
  RTHS_EXECUTABLE="$<TARGET_FILE:rths>"
  RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(rths_tests rths)

# Plug-ins for the loader tests, built as the loader will meet them: MODULE libraries.
foreach(p no_symbol wrong_version faulty)
  add_library(test_plugin_${p} MODULE plugins/${p}.cpp)
  target_link_libraries(test_plugin_${p} PRIVATE rths_core)
  target_compile_options(test_plugin_${p} PRIVATE ${RTHS_WARNINGS})
  add_dependencies(rths_tests test_plugin_${p})
endforeach()
foreach(p batched batched_wrong_layout)
  add_library(test_plugin_${p} MODULE plugins/batched.cpp)
  target_link_libraries(test_plugin_${p} PRIVATE rths_core)
  target_compile_options(test_plugin_${p} PRIVATE ${RTHS_WARNINGS} -ffp-contract=off)
  add_dependencies(rths_tests test_plugin_${p})
endforeach()
target_compile_definitions(test_plugin_batched_wrong_layout PRIVATE RTHS_TEST_WRONG_LAYOUT)
# The example feedforward plug-in (with its batched form), built from examples/ as a user would
# build it (-ffp-contract=off is what an installed rths gives its plug-ins), for the bitwise tests.
add_library(test_plugin_feedforward MODULE ${CMAKE_SOURCE_DIR}/examples/feedforward-plugin/feedforward_pi_controller.cpp)
target_link_libraries(test_plugin_feedforward PRIVATE rths_core)
target_compile_options(test_plugin_feedforward PRIVATE ${RTHS_WARNINGS} -ffp-contract=off)
add_dependencies(rths_tests test_plugin_feedforward)
target_compile_definitions(rths_tests PRIVATE
  RTHS_PLUGIN_BATCHED="$<TARGET_FILE:test_plugin_batched>"
  RTHS_PLUGIN_BATCHED_WRONG_LAYOUT="$<TARGET_FILE:test_plugin_batched_wrong_layout>"
  RTHS_PLUGIN_NO_SYMBOL="$<TARGET_FILE:test_plugin_no_symbol>"
  RTHS_PLUGIN_WRONG_VERSION="$<TARGET_FILE:test_plugin_wrong_version>"
  RTHS_PLUGIN_FAULTY="$<TARGET_FILE:test_plugin_faulty>"
  RTHS_PLUGIN_FEEDFORWARD="$<TARGET_FILE:test_plugin_feedforward>")

# The example plug-ins, built as separate CMake projects against rths installed in a temporary
# prefix, then used in a small campaign.
add_test(NAME "example plug-ins build against an installed rths and run in a campaign"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_example_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties("example plug-ins build against an installed rths and run in a campaign" PROPERTIES TIMEOUT 600
                     LABELS no-sanitizer COST 12)
# --warn NoTests: a ctest entry whose name does not select its test case (ctest splits names at
# ';') fails instead of passing without running anything.
catch_discover_tests(rths_tests EXTRA_ARGS --warn NoTests)
# A clean clone has no test timings for ctest -j to schedule by, and the longest tests, started
# last, held both test runs of CI for half a minute each: those get a COST (about their seconds)
# so that they start first. The Catch2 tests exist only once discovered, so theirs are set in a
# file ctest reads after the discovered list.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)

if(MPI_C_FOUND)
  add_test(NAME "mpirun -np 1, 2 and 3 equal the threaded run"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:rths> ${MPIEXEC_EXECUTABLE})
  set_tests_properties("mpirun -np 1, 2 and 3 equal the threaded run" PROPERTIES TIMEOUT 600 LABELS no-sanitizer)
endif()

# The analysis scripts, with Debian's Python 3 (python3-h5py, python3-numpy, python3-matplotlib).
execute_process(COMMAND ${RTHS_PYTHON} -c "import h5py, numpy, matplotlib" RESULT_VARIABLE RTHS_PYTHON_MISSING
                OUTPUT_QUIET ERROR_QUIET)
if(RTHS_PYTHON_MISSING EQUAL 0)
  add_test(NAME "analysis scripts plot the data of a results file"
           COMMAND ${RTHS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_analysis.py)
  set_tests_properties("analysis scripts plot the data of a results file" PROPERTIES
                       ENVIRONMENT "RTHS_EXECUTABLE=$<TARGET_FILE:rths>;MPLBACKEND=Agg" TIMEOUT 600
                       LABELS no-sanitizer COST 70)
  # The report's index.html in headless Chromium (Debian chromium).
  find_program(RTHS_CHROMIUM NAMES chromium chromium-browser)
  if(RTHS_CHROMIUM)
    add_test(NAME "rths report's index.html renders in Chromium with every figure, and markup from a file stays text"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.sh $<TARGET_FILE:rths> ${RTHS_PYTHON})
    set_tests_properties("rths report's index.html renders in Chromium with every figure, and markup from a file stays text"
                         PROPERTIES ENVIRONMENT "MPLBACKEND=Agg" TIMEOUT 600 LABELS no-sanitizer COST 20)
  else()
    message(WARNING "rths: chromium not found: the HTML report test is skipped")
  endif()
  # Every LaTeX table rths writes compiles cleanly in a plain article (TeX Live, poppler-utils).
  add_test(NAME "every LaTeX output compiles in a plain article without errors, overfull boxes or markup in the text"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/latex_test.sh $<TARGET_FILE:rths>)
  set_tests_properties("every LaTeX output compiles in a plain article without errors, overfull boxes or markup in the text"
                       PROPERTIES TIMEOUT 600 LABELS no-sanitizer COST 12)
  # The I/O fault sweep: an LD_PRELOAD library fails the N-th write, pwrite, fsync, fdatasync,
  # rename or ftruncate of a process; every N of a small rths run, sampled N of tune, reliability
  # and merge, each then resumed and compared bit for bit with a clean run (h5py).
  add_library(rths_io_fault_shim MODULE ${CMAKE_CURRENT_SOURCE_DIR}/faults/io_fault_shim.c)
  target_compile_options(rths_io_fault_shim PRIVATE ${RTHS_WARNINGS})
  target_link_libraries(rths_io_fault_shim PRIVATE ${CMAKE_DL_LIBS})
  add_test(NAME "I/O faults: every failing write, fsync, rename or truncate of run, tune, reliability and merge ends with a message, and the command resumes to the clean results"
           COMMAND ${RTHS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/io_fault_sweep.py $<TARGET_FILE:rths>
                   $<TARGET_FILE:rths_io_fault_shim> ${CMAKE_SOURCE_DIR}/scripts/compare-results.py
                   ${CMAKE_CURRENT_BINARY_DIR}/io-fault-sweep)
  set_tests_properties("I/O faults: every failing write, fsync, rename or truncate of run, tune, reliability and merge ends with a message, and the command resumes to the clean results"
                       PROPERTIES TIMEOUT 1200 LABELS no-sanitizer COST 170)
else()
  message(WARNING "rths: ${RTHS_PYTHON} lacks h5py, numpy or matplotlib: the analysis tests are skipped")
endif()

# The Python module (pytest), run from the build tree.
if(TARGET rths_python)
  execute_process(COMMAND ${RTHS_PYTHON} -c "import pytest, pandas, h5py" RESULT_VARIABLE RTHS_PYTEST_MISSING
                  OUTPUT_QUIET ERROR_QUIET)
  if(RTHS_PYTEST_MISSING EQUAL 0)
    add_test(NAME "the Python module gives the command line's bits, checks its arguments, releases the GIL and stops on Ctrl-C"
             COMMAND ${RTHS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
    set_tests_properties("the Python module gives the command line's bits, checks its arguments, releases the GIL and stops on Ctrl-C"
                         PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RTHS_EXECUTABLE=$<TARGET_FILE:rths>;RTHS_PLUGIN_FEEDFORWARD=$<TARGET_FILE:test_plugin_feedforward>;RTHS_PLUGIN_BATCHED=$<TARGET_FILE:test_plugin_batched>"
                         TIMEOUT 600 LABELS no-sanitizer COST 10)
    # The examples run as written, and check their numbers against the engine's own.
    add_test(NAME "examples/python/compare_controllers.py agrees with rths summary"
             COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/compare_controllers.py
                     --out ${CMAKE_CURRENT_BINARY_DIR}/example-compare --samples 8 --check)
    set_tests_properties("examples/python/compare_controllers.py agrees with rths summary"
                         PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RTHS_EXECUTABLE=$<TARGET_FILE:rths>"
                         TIMEOUT 300 LABELS no-sanitizer)
    add_test(NAME "examples/python/python_controller.py: PI-P written in Python gives the built-in's bits and statistics"
             COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/python_controller.py
                     --out ${CMAKE_CURRENT_BINARY_DIR}/example-python-controller --samples 4 --check)
    set_tests_properties("examples/python/python_controller.py: PI-P written in Python gives the built-in's bits and statistics"
                         PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RTHS_EXECUTABLE=$<TARGET_FILE:rths>"
                         TIMEOUT 300 LABELS no-sanitizer)
    execute_process(COMMAND ${RTHS_PYTHON} -c "import openturns" RESULT_VARIABLE RTHS_OPENTURNS_MISSING
                    OUTPUT_QUIET ERROR_QUIET)
    if(RTHS_OPENTURNS_MISSING EQUAL 0)
      add_test(NAME "examples/python/openturns_sobol.py runs rths.evaluate as its model, with rths simulate's bits"
               COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/openturns_sobol.py --size 64 --check)
      set_tests_properties("examples/python/openturns_sobol.py runs rths.evaluate as its model, with rths simulate's bits"
                           PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RTHS_EXECUTABLE=$<TARGET_FILE:rths>"
                           TIMEOUT 300 LABELS no-sanitizer)
    else()
      message(WARNING "rths: ${RTHS_PYTHON} lacks openturns (python3-openturns): its example is not tested")
    endif()
  else()
    message(WARNING "rths: ${RTHS_PYTHON} lacks pytest, pandas or h5py: the Python module's tests are skipped")
  endif()
endif()

# The MEX gateway under GNU Octave (octave-cli).
if(TARGET rths_mex)
  add_test(NAME "the MEX interface under octave-cli gives the command line's bits and rths summary's numbers"
           COMMAND ${RTHS_OCTAVE_CLI} --no-gui --norc --quiet --eval
                   "addpath('${CMAKE_SOURCE_DIR}/matlab', '${CMAKE_BINARY_DIR}/matlab', '${CMAKE_CURRENT_SOURCE_DIR}/matlab'); d = tempname(); mkdir(d); try, test_rths('$<TARGET_FILE:rths>', d); confirm_recursive_rmdir(false); rmdir(d, 's'); catch e, disp(e.message); for k = 1:numel(e.stack), printf('  at %s line %d\\n', e.stack(k).name, e.stack(k).line); end; exit(1); end")
  set_tests_properties("the MEX interface under octave-cli gives the command line's bits and rths summary's numbers"
                       PROPERTIES TIMEOUT 600 LABELS no-sanitizer COST 10)
endif()

# The repository's own specification (docs/model.md) is what code and docs cite; README is a user's page.
add_test(NAME "docs cite docs/model.md sections that exist, and README stays a user's page"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:rths>)
set_tests_properties("docs cite docs/model.md sections that exist, and README stays a user's page"
                     PROPERTIES LABELS no-sanitizer)
