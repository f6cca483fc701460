// The reference structure of one partitioning case: a 3-DOF shear frame, floor displacements
// relative to the ground, M x'' + C x' + K x = -M ι a_g (docs/model.md §1).
#pragma once

#include <filesystem>
#include <string>

#include "rths/types.hpp"

namespace rths {

struct StructureCase {
  std::string name;            ///< "1".."4" for the benchmark's cases, else the user's label
  Matrix3 mass_kg;             ///< M, kg
  Matrix3 damping_Ns_per_m;    ///< C, N·s/m
  Matrix3 stiffness_N_per_m;   ///< K, N/m
  Vector3 modal_damping_ratios;  ///< ζ of each mode, dimensionless (as stored; informational)

  /// Benchmark case 1..4, read from the shipped `benchmark/cases.json` with its stored C.
  /// Throws InputError for any other number.
  static StructureCase benchmark(int number);

  /// A user-defined case from M, K and modal damping ratios: C = M Φ diag(2 ζ_i ω_i) Φᵀ M with
  /// mass-normalised modes Φ of K φ = ω² M φ. Throws InputError unless M and K are symmetric
  /// positive definite and 0 ≤ ζ_i < 1.
  static StructureCase from_modal_damping(std::string name, const Matrix3& mass_kg,
                                          const Matrix3& stiffness_N_per_m,
                                          const Vector3& modal_damping_ratios);

  /// A user-defined case from a JSON file with one object holding "mass_kg" and
  /// "stiffness_N_per_m" (3×3 arrays of rows) and "modal_damping_ratios" (3 numbers), the layout
  /// of the entries of the benchmark's cases.json. An optional "damping_Ns_per_m" is used as
  /// given. Errors name the file and the key.
  static StructureCase from_json_file(const std::filesystem::path& path);

  /// "1".."4" for a benchmark case, otherwise a JSON case file's path.
  static StructureCase from_name_or_file(const std::string& name_or_path);

  /// Natural frequencies of the undamped structure, rad/s, ascending.
  Vector3 natural_frequencies_rad_per_s() const;
};

}  // namespace rths
