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
  test_asmc.cpp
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
  test_ranking.cpp
  test_delay_tolerance.cpp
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
if(RTHS_UNITY_BUILD)  # as the library's sources (CMakeLists.txt): Catch2's code once a group of 8
  set_target_properties(rths_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
# The test sources are glue around the library's code, which keeps its own optimisation: in the
# sanitizer build they compile at -O0 (-O0 about halves their compile time: 158 CPU-s at -O1), in
# the optimized build at -O1 (-28 % of its -O3 time). Those that compute much in their own code
# keep the library's level (at -O0 the fine-step reference integration took 80 s instead of 10,
# the blocks and stability tests 8 and 10 s more). GCC 12 at -O1 reports a false
# -Wstringop-overflow and -Warray-bounds in test_hdf5_chunks.cpp (a memset in libstdc++'s
# std::fill_n of a std::vector<char>, sized at run time): those two are off for the tests.
if(RTHS_SANITIZE)
  target_compile_options(rths_tests PRIVATE -O0)
  set_source_files_properties(test_reference_response.cpp test_blocks.cpp test_stability.cpp PROPERTIES COMPILE_OPTIONS -O1)
elseif(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(rths_tests PRIVATE -O1 $<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow -Wno-array-bounds>)
  set_source_files_properties(test_reference_response.cpp test_blocks.cpp test_stability.cpp PROPERTIES COMPILE_OPTIONS -O3)
endif()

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

# Suites that need a tool besides the compiler. Each is registered whatever the machine has:
# run when its tools are there; otherwise as a test that ctest reports as skipped (exit code 77),
# or, with RTHS_REQUIRE_ALL_TESTS (scripts/test.sh, hence CI), a configure error naming the
# package. The test count is the same on every machine, and "passed" never means "not run".
option(RTHS_REQUIRE_ALL_TESTS "Fail configuration when an optional test suite's tools are missing" OFF)
set(RTHS_SUITE_MISSING "")
# rths_suite(NAME NEEDS CONDITION...): true (in RTHS_SUITE_OK) when CONDITION holds; else the
# test NAME is registered as skipped, needing NEEDS (packages), or configuration fails.
macro(rths_suite name needs)
  if(${ARGN})
    set(RTHS_SUITE_OK TRUE)
  else()
    set(RTHS_SUITE_OK FALSE)
    if(RTHS_REQUIRE_ALL_TESTS AND NOT RTHS_SANITIZE)
      message(FATAL_ERROR "rths: the test \"${name}\" needs ${needs}: install it (scripts/install-deps.sh does), "
                          "or configure without -DRTHS_REQUIRE_ALL_TESTS=ON to register it as skipped")
    endif()
    message(WARNING "rths: \"${name}\" is registered as skipped: it needs ${needs}")
    add_test(NAME "${name}" COMMAND sh -c "echo 'skipped: this build lacks ${needs}'; exit 77")
    set_tests_properties("${name}" PROPERTIES SKIP_RETURN_CODE 77 LABELS no-sanitizer)
  endif()
endmacro()

execute_process(COMMAND ${RTHS_PYTHON} -c "import h5py, numpy, matplotlib" RESULT_VARIABLE RTHS_ANALYSIS_PYTHON
                OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${RTHS_PYTHON} -c "import pytest, pandas, h5py, scipy" RESULT_VARIABLE RTHS_PYTEST_PYTHON
                OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${RTHS_PYTHON} -c "import openturns" RESULT_VARIABLE RTHS_OPENTURNS_PYTHON
                OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND ${RTHS_PYTHON} -c "import h5py, numpy" RESULT_VARIABLE RTHS_H5PY_PYTHON OUTPUT_QUIET ERROR_QUIET)
find_program(RTHS_CHROMIUM NAMES chromium chromium-browser)
find_program(RTHS_PDFLATEX pdflatex)
find_program(RTHS_PDFTOTEXT pdftotext)
set(RTHS_PYTHON_MODULE_NEEDS "pybind11-dev (the Python module) and python3-pytest, python3-pandas, python3-h5py, python3-scipy")

set(name "mpirun -np 1, 2 and 3 equal the threaded run")
rths_suite("${name}" "libopenmpi-dev and openmpi-bin" MPI_C_FOUND)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:rths> ${MPIEXEC_EXECUTABLE})
  set_tests_properties("${name}" PROPERTIES TIMEOUT 600 LABELS no-sanitizer)
endif()

# The analysis scripts, with Debian's Python 3 (python3-h5py, python3-numpy, python3-matplotlib).
set(name "analysis scripts plot the data of a results file")
rths_suite("${name}" "python3-h5py, python3-numpy and python3-matplotlib" RTHS_ANALYSIS_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND ${RTHS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_analysis.py)
  set_tests_properties("${name}" PROPERTIES ENVIRONMENT "RTHS_EXECUTABLE=$<TARGET_FILE:rths>;MPLBACKEND=Agg" TIMEOUT 600
                       LABELS no-sanitizer COST 70)
endif()

# The report's index.html in headless Chromium (Debian chromium), with the analysis scripts' figures.
set(name "rths report's index.html renders in Chromium with every figure, and markup from a file stays text")
rths_suite("${name}" "chromium and python3-h5py, python3-numpy, python3-matplotlib" RTHS_CHROMIUM AND RTHS_ANALYSIS_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.sh $<TARGET_FILE:rths> ${RTHS_PYTHON})
  set_tests_properties("${name}" PROPERTIES ENVIRONMENT "MPLBACKEND=Agg" TIMEOUT 600 LABELS no-sanitizer COST 20)
endif()

# Every LaTeX table rths writes compiles cleanly in a plain article (TeX Live, poppler-utils).
set(name "every LaTeX output compiles in a plain article without errors, overfull boxes or markup in the text")
rths_suite("${name}" "texlive-latex-base, texlive-latex-recommended and poppler-utils (pdflatex, pdftotext)" RTHS_PDFLATEX AND RTHS_PDFTOTEXT)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/latex_test.sh $<TARGET_FILE:rths>)
  set_tests_properties("${name}" PROPERTIES TIMEOUT 600 LABELS no-sanitizer COST 35)
endif()

# The I/O fault sweep: an LD_PRELOAD library fails the N-th write, pwrite, fsync, fdatasync,
# rename or ftruncate of a process; every N of a small rths run, sampled N of tune, reliability
# and merge, each then resumed and compared bit for bit with a clean run (h5py).
set(name "I/O faults: every failing write, fsync, rename or truncate of run, tune, reliability and merge ends with a message, and the command resumes to the clean results")
rths_suite("${name}" "python3-h5py and python3-numpy" RTHS_H5PY_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_library(rths_io_fault_shim MODULE ${CMAKE_CURRENT_SOURCE_DIR}/faults/io_fault_shim.c)
  target_compile_options(rths_io_fault_shim PRIVATE ${RTHS_WARNINGS})
  target_link_libraries(rths_io_fault_shim PRIVATE ${CMAKE_DL_LIBS})
  add_test(NAME "${name}"
           COMMAND ${RTHS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/io_fault_sweep.py $<TARGET_FILE:rths>
                   $<TARGET_FILE:rths_io_fault_shim> ${CMAKE_SOURCE_DIR}/scripts/compare-results.py
                   ${CMAKE_CURRENT_BINARY_DIR}/io-fault-sweep)
  set_tests_properties("${name}" PROPERTIES TIMEOUT 1200 LABELS no-sanitizer COST 170)
endif()

# The Python module (pytest) and the examples that use it, run from the build tree.
set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RTHS_EXECUTABLE=$<TARGET_FILE:rths>")
set(name "the Python module gives the command line's bits, checks its arguments, releases the GIL and stops on Ctrl-C")
rths_suite("${name}" "${RTHS_PYTHON_MODULE_NEEDS}" TARGET rths_python AND RTHS_PYTEST_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND ${RTHS_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  set_tests_properties("${name}" PROPERTIES
                       ENVIRONMENT "${python_env};RTHS_PLUGIN_FEEDFORWARD=$<TARGET_FILE:test_plugin_feedforward>;RTHS_PLUGIN_BATCHED=$<TARGET_FILE:test_plugin_batched>"
                       TIMEOUT 600 LABELS no-sanitizer COST 10)
endif()
# The examples run as written, and check their numbers against the engine's own.
set(name "examples/python/compare_controllers.py agrees with rths summary")
rths_suite("${name}" "${RTHS_PYTHON_MODULE_NEEDS}" TARGET rths_python AND RTHS_PYTEST_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/compare_controllers.py
                                  --out ${CMAKE_CURRENT_BINARY_DIR}/example-compare --samples 8 --check)
  set_tests_properties("${name}" PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300 LABELS no-sanitizer)
endif()
set(name "examples/python/python_controller.py: PI-P written in Python gives the built-in's bits and statistics")
rths_suite("${name}" "${RTHS_PYTHON_MODULE_NEEDS}" TARGET rths_python AND RTHS_PYTEST_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/python_controller.py
                                  --out ${CMAKE_CURRENT_BINARY_DIR}/example-python-controller --samples 4 --check)
  set_tests_properties("${name}" PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300 LABELS no-sanitizer)
endif()
set(name "examples/python/openturns_sobol.py runs rths.evaluate as its model, with rths simulate's bits")
rths_suite("${name}" "${RTHS_PYTHON_MODULE_NEEDS} and python3-openturns"
           TARGET rths_python AND RTHS_PYTEST_PYTHON EQUAL 0 AND RTHS_OPENTURNS_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}" COMMAND ${RTHS_PYTHON} ${CMAKE_SOURCE_DIR}/examples/python/openturns_sobol.py --size 64 --check)
  set_tests_properties("${name}" PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300 LABELS no-sanitizer)
endif()

# The MEX gateway under GNU Octave (octave-cli).
set(name "the MEX interface under octave-cli gives the command line's bits and rths summary's numbers")
rths_suite("${name}" "octave and liboctave-dev" TARGET rths_mex)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}"
           COMMAND ${RTHS_OCTAVE_CLI} --no-gui --norc --quiet --eval
                   "addpath('${CMAKE_SOURCE_DIR}/matlab', '${CMAKE_BINARY_DIR}/matlab', '${CMAKE_CURRENT_SOURCE_DIR}/matlab'); d = tempname(); mkdir(d); try, test_rths('$<TARGET_FILE:rths>', d); confirm_recursive_rmdir(false); rmdir(d, 's'); catch e, disp(e.message); for k = 1:numel(e.stack), printf('  at %s line %d\\n', e.stack(k).name, e.stack(k).line); end; exit(1); end")
  set_tests_properties("${name}" PROPERTIES TIMEOUT 600 LABELS no-sanitizer COST 10)
endif()

# The repository's own specification (docs/model.md) is what code and docs cite; README is a user's page.
add_test(NAME "docs cite docs/model.md sections that exist, and README stays a user's page"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:rths>)
set_tests_properties("docs cite docs/model.md sections that exist, and README stays a user's page"
                     PROPERTIES LABELS no-sanitizer)

# The ports of the published controllers (AMB, NSMC, ASMC) against independent transcriptions
# of the authors' block code in GNU Octave (tests/octave/), fed the same recorded inputs.
add_executable(rths_controller_trace octave/controller_trace.cpp)
target_link_libraries(rths_controller_trace PRIVATE rths_core)
target_compile_options(rths_controller_trace PRIVATE ${RTHS_WARNINGS})
find_program(RTHS_OCTAVE_FOR_PORTS octave-cli)
if(RTHS_OCTAVE_FOR_PORTS)
  execute_process(COMMAND ${RTHS_OCTAVE_FOR_PORTS} --no-gui --norc --quiet --eval "pkg load signal control"
                  RESULT_VARIABLE RTHS_OCTAVE_SIGNAL OUTPUT_QUIET ERROR_QUIET)
else()
  set(RTHS_OCTAVE_SIGNAL 1)
endif()
foreach(type amb nsmc asmc)
  set(name "the ${type} port gives the command and parameters of its Octave transcription (1e-9)")
  rths_suite("${name}" "octave, octave-signal and octave-control" RTHS_OCTAVE_FOR_PORTS AND RTHS_OCTAVE_SIGNAL EQUAL 0)
  if(RTHS_SUITE_OK)
    add_test(NAME "${name}"
             COMMAND sh -c "d=$(mktemp -d) && $<TARGET_FILE:rths_controller_trace> ${type} 1 $d/trace && ${RTHS_OCTAVE_FOR_PORTS} --no-gui --norc --quiet --eval \"addpath('${CMAKE_CURRENT_SOURCE_DIR}/octave'); try, check_port('${type}', '$d/trace'); catch e, disp(e.message); exit(1); end\"; s=$?; rm -rf $d; exit $s")
    set_tests_properties("${name}" PROPERTIES TIMEOUT 900 LABELS no-sanitizer COST 20)
  endif()
endforeach()

# Installing: a moved install tree and pip into a fresh venv (tests/install_test.sh).
set(name "a moved install tree and a pip install each run the quickstart, Python, the plug-in example and Octave")
execute_process(COMMAND ${RTHS_PYTHON} -c "import setuptools, venv, pip" RESULT_VARIABLE RTHS_PIP_PYTHON OUTPUT_QUIET ERROR_QUIET)
rths_suite("${name}" "python3-venv, python3-pip, python3-setuptools, pybind11-dev, octave and liboctave-dev"
           TARGET rths_python AND TARGET rths_mex AND RTHS_PIP_PYTHON EQUAL 0)
if(RTHS_SUITE_OK)
  add_test(NAME "${name}"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${RTHS_PYTHON} ${RTHS_OCTAVE_CLI})
  set_tests_properties("${name}" PROPERTIES TIMEOUT 900 LABELS no-sanitizer COST 10)
endif()
