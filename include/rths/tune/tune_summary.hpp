// The tables of a tuning (`rths tune`, `rths report TUNE.h5`): the search, the best set, the
// validation on fresh plants and paired comparisons there.
#pragma once

#include <vector>

#include "rths/io/table.hpp"
#include "rths/tune/tune_file.hpp"

namespace rths {

std::vector<Table> tune_tables(const TuneFile& tuning, TableFormat format);

}  // namespace rths
