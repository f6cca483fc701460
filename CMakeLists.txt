cmake_minimum_required(VERSION 3.25)
project(rths VERSION 0.3.0 LANGUAGES C CXX
        DESCRIPTION "Monte Carlo robustness studies of controllers for real-time hybrid simulation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RTHS_BUILD_TESTS "Build the test suite" ON)
option(RTHS_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(RTHS_WITH_MPI "Distribute `rths run` over MPI ranks when MPI is found" ON)
option(RTHS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RTHS_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(RTHS_WITH_PYTHON "Build the Python module (pybind11) when pybind11 is found" ON)
option(RTHS_UNITY_BUILD "Compile the library's, the command's and the tests' sources in groups of 8 (below)" ON)

if(RTHS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")  # UBSan on rths's code, not on the system's headers
    add_compile_options(-fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/tests/ubsan-ignorelist.txt)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()
if(RTHS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RTHS_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(toml11 REQUIRED)
find_package(HWY 1.0 REQUIRED)
find_package(ZLIB REQUIRED)
# rths tune's optimisers: Debian libnlopt-cxx-dev (the C++ build, target NLopt::nlopt_cxx).
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "rths needs NLopt's C++ build (Debian: libnlopt-cxx-dev); found ${NLopt_DIR}")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Warnings as errors on project code only. g++ 12 reports false -Wrestrict errors inside
# libstdc++ for `"literal" + std::string` at -O2/-O3 (GCC bug 105329); that one is turned off.
set(RTHS_WARNINGS -Wall -Wextra -Wpedantic -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND RTHS_WARNINGS -Wno-restrict)
endif()

# Git commit, recorded in results files and printed by --version.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RTHS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RTHS_GIT_COMMIT)
  set(RTHS_GIT_COMMIT "unknown")
endif()
# A new commit or checkout re-runs this configure step at the next build, so that the commit
# recorded in results files is the one built, not the one configured first.
foreach(ref HEAD HEAD_REF)
  if(ref STREQUAL "HEAD_REF")
    execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(ref)
    execute_process(COMMAND git rev-parse --path-format=absolute --git-path ${ref} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                    OUTPUT_VARIABLE ref_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(ref_file AND EXISTS ${ref_file})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ref_file})
    endif()
  endif()
endforeach()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/rths/version.hpp @ONLY)

# The engine's sources in two lists: what every run computes and the statistics over runs
# (RTHS_RUN_SOURCES: the plant, the structure, the controllers, the loop, the linear analysis,
# sampling, estimators), and what reads, writes and orchestrates around them (RTHS_SETUP_SOURCES:
# study files, results and journal files, campaigns, the tuning and reliability drivers, the
# registries). Both compile alike in the optimized build; the sanitizer build compiles the setup
# at -O0 (below).
set(RTHS_RUN_SOURCES
  src/io/motion_files.cpp
  src/model/structure_case.cpp
  src/model/numerical_substructure.cpp
  src/model/ground_motion.cpp
  src/model/reference_response.cpp
  src/plant/plant_parameters.cpp
  src/control/tustin_filter.cpp
  src/control/kalman_gain.cpp
  src/control/pi_p_controller.cpp
  src/control/smc_controller.cpp
  src/control/amb_controller.cpp
  src/control/asmc_controller.cpp
  src/control/digital_filter.cpp
  src/control/nsmc_controller.cpp
  src/control/blocks_controller.cpp
  src/simulation/scenario.cpp
  src/simulation/simulation.cpp
  src/simulation/batch_kernel.cpp
  src/simulation/single_run.cpp
  src/simulation/criteria.cpp
  src/simulation/run_quantity.cpp
  src/simulation/noise_cache.cpp
  src/stability/linearised_loop.cpp
  src/stability/delay_tolerance.cpp
  src/stability/stability_margins.cpp
  src/stats/ranking.cpp
  src/study/distribution.cpp
  src/study/sampler.cpp
  src/stats/counter_random.cpp
  src/stats/statistic.cpp
  src/stats/statistics.cpp
  src/stats/summary.cpp
  src/stats/sensitivity.cpp
  src/study/objective.cpp
  src/study/tune_constraint.cpp
  src/study/failure_event.cpp
  src/reliability/standard_normal.cpp
  src/reliability/monte_carlo.cpp
  src/reliability/subset_simulation.cpp
  src/reliability/design_point.cpp
  src/reliability/worst_case.cpp
  src/reliability/engine_limit_state.cpp
)
set(RTHS_SETUP_SOURCES
  src/util/test_hooks.cpp
  src/util/interruption.cpp
  src/util/huge_page_allocator.cpp
  src/util/utc_time.cpp
  src/util/available_cpus.cpp
  src/util/toml_text.cpp
  src/io/data_paths.cpp
  src/io/mat_file_check.cpp
  src/io/mat_matrices.cpp
  src/io/formats_module.cpp
  src/io/hdf5_file.cpp
  src/io/history_datasets.cpp
  src/io/history_writer.cpp
  src/plant/plant_parameter_schema.cpp
  src/control/parameter_schema.cpp
  src/control/controller_registry.cpp
  src/control/block_diagram.cpp
  src/control/controller_factory.cpp
  src/control/controller_parameters.cpp
  src/control/plugin_loader.cpp
  src/control/python_support.cpp
  src/simulation/numerics_version.cpp
  src/stats/stability_table.cpp
  src/stability/stability_study.cpp
  src/io/run_journal.cpp
  src/io/text_file.cpp
  src/io/output_format.cpp
  src/io/run_export.cpp
  src/io/results_file.cpp
  src/io/table.cpp
  src/campaign/results_so_far.cpp
  src/study/study.cpp
  src/tune/tune_spec.cpp
  src/reliability/reliability_spec.cpp
  src/campaign/campaign.cpp
  src/campaign/campaign_runner.cpp
  src/campaign/history_replay.cpp
  src/campaign/run_replay.cpp
  src/campaign/shard_merge.cpp
  src/tune/tuner.cpp
  src/tune/best_study.cpp
  src/tune/tune_summary.cpp
  src/io/progress_display.cpp
  src/io/journal_file.cpp
  src/tune/tune_journal.cpp
  src/tune/tune_file.cpp
  src/study/design_file.cpp
  src/api/engine.cpp
  src/reliability/reliability_file.cpp
  src/reliability/reliability_study.cpp
  src/reliability/reliability_tables.cpp
)
# The sanitizer build runs the run sources' code at -O1 (its tests simulate much) and the setup,
# glue its tests spend little time in, at -O0: with ASan and UBSan -O0 about halves a source's
# compile time (study.cpp 20 → 10 s), as for the test sources (tests/CMakeLists.txt). The setup's
# objects come from a static library linked whole after the run sources' objects, so that where
# both instantiate one template (Eigen's, the standard library's) the linker keeps the -O1 copy:
# it keeps the first it meets (with the -O0 copies first, the delay-margin test took 4x as long).
if(RTHS_SANITIZE)
  add_library(rths_core_setup STATIC ${RTHS_SETUP_SOURCES})
  target_compile_options(rths_core_setup PRIVATE -O0)
  add_library(rths_core SHARED ${RTHS_RUN_SOURCES})
  target_link_libraries(rths_core PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,rths_core_setup>")
  # The sanitizers link executables with --export-dynamic: without this, librths's calls to the
  # templates it shares with them (Eigen's small accessors, the standard library's) bound to the
  # executable's copies, which the command and the tests compile at -O0 (in the delay-margin
  # search, Eigen's Householder steps through rths_tests' unoptimised accessors).
  target_link_options(rths_core PRIVATE -Wl,-Bsymbolic-functions)
  set(RTHS_CORE_TARGETS rths_core rths_core_setup)
else()
  add_library(rths_core SHARED ${RTHS_RUN_SOURCES} ${RTHS_SETUP_SOURCES})
  set(RTHS_CORE_TARGETS rths_core)
endif()
add_library(rths::rths ALIAS rths_core)
# librths.so: the engine, shared by the rths executable and by controller plug-ins.
set_target_properties(rths_core PROPERTIES OUTPUT_NAME rths EXPORT_NAME rths
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(rths_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
         $<INSTALL_INTERFACE:include>)
target_include_directories(rths_core SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)
target_link_libraries(rths_core PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS})
foreach(t IN LISTS RTHS_CORE_TARGETS)  # what the engine's sources compile with, in either target
  if(NOT t STREQUAL "rths_core")
    target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
    target_include_directories(${t} SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
    target_link_libraries(${t} PRIVATE Eigen3::Eigen)
  endif()
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json TBB::tbb toml11::toml11 hwy::hwy fmt::fmt ZLIB::ZLIB
                                     NLopt::nlopt_cxx)
  target_compile_definitions(${t} PRIVATE RTHS_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                          RTHS_SOURCE_ANALYSIS_DIR="${CMAKE_SOURCE_DIR}/analysis")
  # No fused multiply-add anywhere in the engine: a lane of the batched kernel must compute the
  # same bits as the run alone, whichever instruction set is dispatched (FMA rounds once, not
  # twice). -fno-math-errno: std::sqrt needs no errno check and vectorises (the same correctly
  # rounded value).
  target_compile_options(${t} PRIVATE ${RTHS_WARNINGS} -ffp-contract=off -fno-math-errno)
endforeach()
# The batched kernel's rounding (std::trunc lane by lane, lanes.hpp) becomes one vector
# instruction only without -ftrapping-math (GCC keeps a scalar one per lane otherwise); only the
# floating-point exception flags, which rths never reads, can differ, never a value.
set_source_files_properties(src/simulation/batch_kernel.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# One run's loop (PI-P and SMC on double) without loop vectorisation: GCC turned SMC's RK4 stage
# updates over its 18 states (sized at run time) into 512-bit loads of the derivatives that the
# stage had just stored one by one, and each such load waited for the stores to reach the cache
# (failed store-to-load forwarding, 12 % of the run's samples on three vaddpd). Scalar updates:
# SMC's run 31 → 25 ms, PI-P's unchanged, the same bits (element-wise operations either way).
# (clang's loop vectoriser: -fno-vectorize.)
set_source_files_properties(src/simulation/single_run.cpp PROPERTIES COMPILE_OPTIONS
                            "$<IF:$<CXX_COMPILER_ID:GNU>,-fno-tree-loop-vectorize,-fno-vectorize>")
if(RTHS_SANITIZE)
  # The sanitizer build's tests run the kernel in the machine's best target and pinned to the
  # baseline (tests/test_batch.cpp), never in the targets between: those are not compiled there
  # (the two dispatched files are a quarter of that build's compile time).
  target_compile_definitions(rths_core PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX2)")
endif()
# Plug-ins built against rths get it too: their batched form must compute their runs' bits.
target_compile_options(rths_core INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)

# HDF5 (and matio, which links it) pull in 36 libraries (curl, OpenSSL, GnuTLS, Kerberos, LDAP),
# 15 ms at every start: they live in a module that librths loads the first time a command reads
# or writes an HDF5 or .mat file (src/io/formats_module.hpp). Its symbols are hidden but for the
# one entry point, so that its rths::h5 and librths's forwarding one never mix.
add_library(rths_formats MODULE src/io/hdf5_module.cpp src/io/fletcher32.cpp src/io/mat_module.cpp src/io/formats_module_entry.cpp)
target_include_directories(rths_formats PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
target_include_directories(rths_formats SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(rths_formats PRIVATE ${HDF5_C_LIBRARIES} PkgConfig::MATIO TBB::tbb ZLIB::ZLIB Eigen3::Eigen)
target_compile_options(rths_formats PRIVATE ${RTHS_WARNINGS})
set_target_properties(rths_formats PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(rths_core rths_formats)  # whatever links librths finds the module beside it

add_executable(rths
  src/cli/main.cpp
  src/cli/simulate_command.cpp
  src/cli/reproduce_command.cpp
  src/cli/run_command.cpp
  src/cli/results_commands.cpp
  src/cli/merge_command.cpp
  src/cli/report_command.cpp
  src/cli/report_html.cpp
  src/cli/controllers_command.cpp
  src/cli/parameters_command.cpp
  src/cli/tune_command.cpp
  src/cli/reliability_command.cpp
  src/cli/stability_command.cpp
  src/cli/mpi_loader.cpp
)
target_link_libraries(rths PRIVATE rths_core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(rths PRIVATE ${CMAKE_SOURCE_DIR}/src)
# MPI lives in a module that `rths run` loads only when mpirun/srun started it, so that no other
# command loads MPI's libraries (src/cli/mpi_ranks.hpp).
include(GNUInstallDirs)
target_compile_definitions(rths PRIVATE RTHS_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
if(RTHS_SANITIZE)
  target_compile_options(rths PRIVATE -O0)  # the command's code is glue, as RTHS_SETUP_SOURCES
endif()
if(RTHS_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  message(STATUS "rths: MPI found (${MPI_C_LIBRARY_VERSION_STRING}); rths run distributes over ranks")
  add_library(rths_mpi MODULE src/cli/mpi_ranks.cpp)
  target_link_libraries(rths_mpi PRIVATE rths_core MPI::MPI_C fmt::fmt)
  target_include_directories(rths_mpi PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(rths_mpi PRIVATE ${RTHS_WARNINGS})
  set_target_properties(rths_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                        INSTALL_RPATH "$ORIGIN")
  add_dependencies(rths rths_mpi)
else()
  message(STATUS "rths: built without MPI")
endif()
target_compile_options(rths PRIVATE ${RTHS_WARNINGS})
target_compile_definitions(rths PRIVATE RTHS_SOURCE_ANALYSIS_DIR="${CMAKE_SOURCE_DIR}/analysis")

if(RTHS_BUILD_BENCHMARKS)
  add_executable(rths_bench_reliability bench/bench_reliability.cpp)
  target_link_libraries(rths_bench_reliability PRIVATE rths_core fmt::fmt)
  target_compile_options(rths_bench_reliability PRIVATE ${RTHS_WARNINGS})
  add_executable(rths_bench_stability bench/bench_stability.cpp)
  target_link_libraries(rths_bench_stability PRIVATE rths_core fmt::fmt)
  target_compile_options(rths_bench_stability PRIVATE ${RTHS_WARNINGS})
  add_executable(rths_bench_delay_tolerance bench/bench_delay_tolerance.cpp)
  target_link_libraries(rths_bench_delay_tolerance PRIVATE rths_core fmt::fmt)
  target_compile_options(rths_bench_delay_tolerance PRIVATE ${RTHS_WARNINGS})
  add_executable(rths_bench_simulation bench/bench_simulation.cpp)
  target_link_libraries(rths_bench_simulation PRIVATE rths_core fmt::fmt)
  target_include_directories(rths_bench_simulation PRIVATE ${CMAKE_SOURCE_DIR}/src)  # the noise cache
  target_compile_options(rths_bench_simulation PRIVATE ${RTHS_WARNINGS})
  add_executable(rths_bench_study_split bench/bench_study_split.cpp)
  target_link_libraries(rths_bench_study_split PRIVATE rths_core fmt::fmt)
  target_compile_options(rths_bench_study_split PRIVATE ${RTHS_WARNINGS})
  add_executable(rths_bench_campaign bench/bench_campaign.cpp)
  target_link_libraries(rths_bench_campaign PRIVATE rths_core fmt::fmt)
  target_compile_options(rths_bench_campaign PRIVATE ${RTHS_WARNINGS})
  # One benchmark built for three instruction sets: what a wider vector buys per lane-tick here.
  foreach(isa IN ITEMS baseline avx2 avx512)
    set(name rths_bench_lane_width)
    set(flags "")
    if(isa STREQUAL "avx2")
      set(name rths_bench_lane_width_avx2)
      set(flags -mavx2)
    elseif(isa STREQUAL "avx512")
      set(name rths_bench_lane_width_avx512)
      set(flags -mavx512f -mavx512dq -mavx512vl -mfma)  # Eigen wants FMA with AVX-512; -ffp-contract=off keeps it unused
    endif()
    add_executable(${name} bench/bench_lane_width.cpp)
    target_link_libraries(${name} PRIVATE rths_core fmt::fmt)
    target_compile_options(${name} PRIVATE ${RTHS_WARNINGS} -ffp-contract=off -Wno-psabi ${flags})
  endforeach()
endif()

# The Python module: rths._rths (src/python/module.cpp) and the package around it (python/rths),
# importable from the build tree with PYTHONPATH=build/python. Debian's Python (python3-dev,
# python3-numpy, python3-pandas): the interpreter the analysis scripts use too.
set(RTHS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with h5py, numpy, pandas and matplotlib")
if(RTHS_WITH_PYTHON AND NOT RTHS_SANITIZE AND EXISTS ${RTHS_PYTHON})
  set(Python_EXECUTABLE ${RTHS_PYTHON})
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  message(STATUS "rths: Python module for ${RTHS_PYTHON} (pybind11 ${pybind11_VERSION})")
  pybind11_add_module(rths_python MODULE NO_EXTRAS src/python/module.cpp src/python/python_controller.cpp)
  target_link_libraries(rths_python PRIVATE rths_core toml11::toml11 fmt::fmt)
  target_include_directories(rths_python PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(rths_python PRIVATE ${RTHS_WARNINGS})
  set(RTHS_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
      "Where cmake --install puts the Python package rths (relative to the prefix)")
  # Installed, the module finds librths relative to itself: three folders up in an install tree
  # (<prefix>/lib/python3/dist-packages/rths), or the package's own lib/ (pip, setup.py).
  set_target_properties(rths_python PROPERTIES OUTPUT_NAME _rths
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/rths
                        INSTALL_RPATH "$ORIGIN/../../..;$ORIGIN/lib")
  file(GLOB RTHS_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/rths/*.py ${CMAKE_SOURCE_DIR}/python/rths/*.pyi
       ${CMAKE_SOURCE_DIR}/python/rths/py.typed)
  foreach(f IN LISTS RTHS_PYTHON_SOURCES)
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${CMAKE_BINARY_DIR}/python/rths/${name} COPYONLY)
  endforeach()
  # librths_python.so: the same controllers for the rths command and the MEX gateway, which load
  # it beside librths when a study names type = "python" (src/control/python_support.hpp).
  add_library(rths_python_support MODULE src/python/embedded_python.cpp src/python/python_controller.cpp)
  target_link_libraries(rths_python_support PRIVATE rths_core pybind11::embed)
  target_include_directories(rths_python_support PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_options(rths_python_support PRIVATE ${RTHS_WARNINGS})
  set_target_properties(rths_python_support PROPERTIES OUTPUT_NAME rths_python PREFIX lib
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON INSTALL_RPATH "$ORIGIN")
  add_dependencies(rths rths_python_support)
  install(TARGETS rths_python_support LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS rths_python LIBRARY DESTINATION ${RTHS_PYTHON_INSTALL_DIR}/rths)
  install(FILES ${RTHS_PYTHON_SOURCES} DESTINATION ${RTHS_PYTHON_INSTALL_DIR}/rths)
else()
  message(STATUS "rths: built without the Python module (needs pybind11-dev and ${RTHS_PYTHON})")
endif()

# The MATLAB/Octave gateway (matlab/rths_mex.cpp, the C MEX API with interleaved complex), built
# for GNU Octave when its mkoctfile is there (Debian octave, liboctave-dev): build/matlab/rths_mex.mex,
# used by the +rths package in matlab/. MATLAB builds the same source with matlab/build_mex.m.
option(RTHS_WITH_OCTAVE "Build the MEX gateway for GNU Octave when mkoctfile is found" ON)
if(RTHS_WITH_OCTAVE AND NOT RTHS_SANITIZE)
  find_program(RTHS_MKOCTFILE mkoctfile)
  find_program(RTHS_OCTAVE_CLI octave-cli)
endif()
if(RTHS_MKOCTFILE AND RTHS_OCTAVE_CLI)
  execute_process(COMMAND ${RTHS_MKOCTFILE} -p OCTINCLUDEDIR OUTPUT_VARIABLE RTHS_OCTAVE_INCLUDE OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${RTHS_MKOCTFILE} -p OCTLIBDIR OUTPUT_VARIABLE RTHS_OCTAVE_LIBDIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  message(STATUS "rths: MEX gateway for Octave (${RTHS_OCTAVE_INCLUDE})")
  add_library(rths_mex MODULE matlab/rths_mex.cpp)
  target_include_directories(rths_mex SYSTEM PRIVATE ${RTHS_OCTAVE_INCLUDE})
  target_compile_definitions(rths_mex PRIVATE MX_HAS_INTERLEAVED_COMPLEX=1)
  target_link_directories(rths_mex PRIVATE ${RTHS_OCTAVE_LIBDIR})
  target_link_libraries(rths_mex PRIVATE rths_core octinterp octave)
  target_compile_options(rths_mex PRIVATE ${RTHS_WARNINGS})
  set_target_properties(rths_mex PROPERTIES PREFIX "" SUFFIX ".mex" OUTPUT_NAME rths_mex
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/matlab)
else()
  message(STATUS "rths: built without the Octave MEX gateway (needs octave and liboctave-dev)")
endif()

# The example feedforward plug-in (examples/feedforward-plugin), built as a user builds it, for
# the studies that compare it with the built-in controllers (studies/controllers.toml).
add_library(feedforward_pi MODULE examples/feedforward-plugin/feedforward_pi_controller.cpp)
target_link_libraries(feedforward_pi PRIVATE rths_core)
target_compile_options(feedforward_pi PRIVATE ${RTHS_WARNINGS} -ffp-contract=off)
set_target_properties(feedforward_pi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

# What a user of the command line and of Python needs, and nothing else (scripts/quickstart.sh):
# the rths command, librths with its HDF5/MAT module (and the MPI module), the Python module.
add_custom_target(rths_user)
add_dependencies(rths_user rths rths_formats)
if(TARGET rths_python)
  add_dependencies(rths_user rths_python)
endif()

if(RTHS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)

# Unity builds: the sources of the library, the command and the test binary compile in groups of
# 8, one translation unit a group, so that what they share (CLI11's, Catch2's and fmt's inline
# code, Eigen's and the standard library's templates) is compiled once a group instead of once a
# source: the build's largest saving on 2 cores (docs/performance.md, "CI's time"). Sources with
# options of their own (the batched kernel, the single run) compile alone. The values are the
# same either way (no fused multiply-add, no fast math); names at namespace scope must then be
# unique across a target's sources (an anonymous namespace is one per group).
if(RTHS_UNITY_BUILD)
  set_target_properties(${RTHS_CORE_TARGETS} rths PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

# What the sanitizer build's tests (ctest -LE no-sanitizer) and scripts/fuzz.sh run, and nothing
# else (scripts/sanitize.sh builds this target): the test binary with its plug-ins, the rths
# command it starts, and the fuzz targets with their regression runners.
add_custom_target(rths_sanitizer_suite)
add_dependencies(rths_sanitizer_suite rths)  # with librths and its formats module
if(RTHS_BUILD_TESTS)
  add_dependencies(rths_sanitizer_suite rths_tests)
endif()
foreach(t IN LISTS RTHS_FUZZ_TARGETS)
  foreach(exe fuzz_${t} fuzz_regression_${t})
    if(TARGET ${exe})
      add_dependencies(rths_sanitizer_suite ${exe})
    endif()
  endforeach()
endforeach()

# Installation: the executable, librths, the public headers, the data and a CMake package, so
# that a plug-in's CMakeLists needs only find_package(rths) and target_link_libraries(... rths::rths).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(rths PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS rths RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET rths_mpi)
  install(TARGETS rths_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(TARGETS rths_formats LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rths_core EXPORT rthsTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/rths DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/generated/rths/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rths)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/data)
install(DIRECTORY analysis/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/analysis
        FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE
        PATTERN "__pycache__" EXCLUDE)
# What users start from and read: the shipped studies, the examples, the docs; and the MATLAB/Octave
# package with its MEX, which finds librths relative to itself (<prefix>/share/rths/matlab).
install(DIRECTORY studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/studies)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/examples PATTERN "build" EXCLUDE PATTERN "results" EXCLUDE)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY matlab/+rths DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/matlab)
if(TARGET rths_mex)
  set_target_properties(rths_mex PROPERTIES INSTALL_RPATH "$ORIGIN/../../../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS rths_mex LIBRARY DESTINATION ${CMAKE_INSTALL_DATADIR}/rths/matlab)
endif()
install(TARGETS feedforward_pi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/rths/plugins)
install(EXPORT rthsTargets NAMESPACE rths:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rths)
configure_package_config_file(cmake/rthsConfig.cmake.in ${CMAKE_BINARY_DIR}/rthsConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rths)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rthsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rthsConfig.cmake ${CMAKE_BINARY_DIR}/rthsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rths)
