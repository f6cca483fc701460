# Fuzz targets for the untrusted inputs: study files and every motion-file reader. With
# RTHS_BUILD_FUZZERS (clang), each is a libFuzzer binary (scripts/fuzz.sh runs them for a
# bounded time); in every build, the same entry functions run once on the regression inputs
# in fuzz/regressions/ and the seed corpus, as ordinary tests.
set(RTHS_FUZZ_TARGETS study motion_text motion_at2 motion_mat)
set(RTHS_FUZZ_TARGETS ${RTHS_FUZZ_TARGETS} PARENT_SCOPE)  # the sanitizer build's target lists them
set(source_study fuzz_study.cpp)
set(source_motion_text fuzz_motion.cpp)
set(source_motion_at2 fuzz_motion.cpp)
set(source_motion_mat fuzz_motion.cpp)
set(reader_motion_text 0)
set(reader_motion_at2 1)
set(reader_motion_mat 2)

foreach(t ${RTHS_FUZZ_TARGETS})
  set(kinds regression)
  if(RTHS_BUILD_FUZZERS)
    list(APPEND kinds fuzzer)
  endif()
  foreach(kind ${kinds})
    if(kind STREQUAL "fuzzer")
      set(exe fuzz_${t})
      add_executable(${exe} ${source_${t}})
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    else()
      set(exe fuzz_regression_${t})
      add_executable(${exe} ${source_${t}} regression_main.cpp)
    endif()
    target_link_libraries(${exe} PRIVATE rths_core)
    target_compile_options(${exe} PRIVATE ${RTHS_WARNINGS})
    if(DEFINED reader_${t})
      target_compile_definitions(${exe} PRIVATE RTHS_FUZZ_READER=${reader_${t}})
    endif()
  endforeach()
  if(RTHS_BUILD_TESTS)
    add_test(NAME "fuzz regressions and seeds: ${t}"
             COMMAND fuzz_regression_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
endforeach()
