// Combining the shard files of one study (from `rths run --shard K/N` or MPI ranks) into one
// results file, with every check a careful user would make by hand.
#pragma once

#include <filesystem>
#include <vector>

#include "rths/io/results_file.hpp"

namespace rths {

/// Merges the shards into complete results. Refuses, naming what is wrong: a file of another
/// study (its hash), a different shard count, the same shard twice, a run present in two files,
/// missing shards (their indices), or shards with runs still pending (resume them first).
ResultsFile merge_shards(const std::vector<std::filesystem::path>& shards);

}  // namespace rths
