# Read by ctest after the discovered Catch2 tests (tests/CMakeLists.txt): the longest of them,
# with a COST of about their seconds in the sanitizer build, so that ctest -j starts them first.
# A name that matches no test is ignored without a word: keep these in step with the tests.
foreach(name_cost
    "the bitwise tests hold with every instruction set this machine can dispatch|70"
    "20 kills aimed by progress, some inside a commit: resume ends with the uninterrupted results|22"
    "a batch of PI-P or SMC runs equals the runs alone, bit for bit, on every case and excitation|15"
    "PI-P written as blocks gives the built-in PI-P's J1-J9 bit for bit, alone and in batches|15"
    "the exact reference response matches an independent fine-step integration|13")
  string(REPLACE "|" ";" pair "${name_cost}")
  list(GET pair 0 name)
  list(GET pair 1 cost)
  set_tests_properties("${name}" PROPERTIES COST ${cost})
endforeach()
