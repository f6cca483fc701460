// A shared library that is not an rths plug-in: no entry symbols.
extern "C" int some_other_function() { return 42; }
