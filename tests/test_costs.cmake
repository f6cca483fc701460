# Read by ctest after the discovered Catch2 tests (tests/CMakeLists.txt): the longest of them,
# with a COST of about their seconds in the sanitizer build, so that ctest -j starts them first.
# A name that matches no test is ignored without a word: keep these in step with the tests.
foreach(name_cost
    "subset simulation on the engine agrees with a Monte Carlo of 20,000 runs, for any thread count|58"
    "rths tune: the best study reproduces the best objective bitwise, and a kill -9 resumes to the same path|51"
    "subset simulation sees a loss of stability: 'unstable' and 'not-ok' against Monte Carlo|46"
    "rths tune respects bounds, avoids the force-limit region, and is deterministic for any thread count|12"
    "the bitwise tests hold with every instruction set this machine can dispatch|37"
    "stability: the delay margin is the first whole-tick delay the augmented map finds unstable|36"
    "rths tune with a margin constraint keeps the margin, ranks misses by violation, and validates with P_f|32"
    "rths stability: a stability file, its JSON rows with exactly the documented keys, the same for any thread count|19"
    "20 kills aimed by progress, some inside a commit: resume ends with the uninterrupted results|13"
    "rths reliability resumes after kill -9 to the same estimate, and rths summary reads its file|11"
    "every --format takes the same names: md and markdown alike, and export honours json|11"
    "a batch of PI-P or SMC runs equals the runs alone, bit for bit, on every case and excitation|10"
    "PI-P written as blocks gives the built-in PI-P's J1-J9 bit for bit, alone and in batches|9"
    "the exact reference response matches an independent fine-step integration|9"
    "delay tolerance: the bisection finds what a scan of every whole tick finds, for every built-in controller and case|15")
  string(REPLACE "|" ";" pair "${name_cost}")
  list(GET pair 0 name)
  list(GET pair 1 cost)
  set_tests_properties("${name}" PROPERTIES COST ${cost})
endforeach()
