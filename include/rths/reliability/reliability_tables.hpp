// The tables of a reliability file (`rths summary REL.h5`, `rths reliability`'s output): one row
// per controller entry × case × motion with the method, P_f, CoV, the exact interval (Monte
// Carlo), runs, levels and β (JSON keys exactly: controller, case, motion, method, failure
// probability, CoV, CI95 low, CI95 high, runs, levels, beta; null where a method has no such
// figure, full precision); and, for the design point or the worst case, the point in the
// parameters' units with the run there.
#pragma once

#include <vector>

#include "rths/io/table.hpp"
#include "rths/reliability/reliability_file.hpp"

namespace rths {

std::vector<Table> reliability_tables(const ReliabilityFile& file);

}  // namespace rths
