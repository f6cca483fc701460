#include "rths/model/structure_case.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rths/error.hpp"
#include "rths/io/data_paths.hpp"

namespace rths {
namespace {

using nlohmann::json;

json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open case file '" + path.string() + "'");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError("case file '" + path.string() + "' is not valid JSON: " + e.what());
  }
}

double finite_number(const json& v, const std::string& where) {
  if (!v.is_number()) throw InputError(where + ": expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(where + ": expected a finite number");
  return x;
}

Matrix3 matrix3(const json& obj, const std::string& key, const std::string& where) {
  if (!obj.contains(key)) throw InputError(where + ": missing key '" + key + "'");
  const json& m = obj.at(key);
  if (!m.is_array() || m.size() != 3) {
    throw InputError(where + ": '" + key + "' must be a 3×3 array of rows");
  }
  Matrix3 out;
  for (int i = 0; i < 3; ++i) {
    if (!m[i].is_array() || m[i].size() != 3) {
      throw InputError(where + ": '" + key + "' row " + std::to_string(i + 1) +
                       " must hold 3 numbers");
    }
    for (int j = 0; j < 3; ++j) {
      out(i, j) = finite_number(m[i][j], where + ": '" + key + "'[" + std::to_string(i + 1) + "][" +
                                             std::to_string(j + 1) + "]");
    }
  }
  return out;
}

Vector3 vector3(const json& obj, const std::string& key, const std::string& where) {
  if (!obj.contains(key)) throw InputError(where + ": missing key '" + key + "'");
  const json& v = obj.at(key);
  if (!v.is_array() || v.size() != 3) throw InputError(where + ": '" + key + "' must hold 3 numbers");
  Vector3 out;
  for (int i = 0; i < 3; ++i) {
    out(i) = finite_number(v[i], where + ": '" + key + "'[" + std::to_string(i + 1) + "]");
  }
  return out;
}

void require_spd(const Matrix3& m, const std::string& what) {
  if (!m.isApprox(m.transpose(), 1e-12)) throw InputError(what + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Matrix3> es(m);
  if (es.info() != Eigen::Success || es.eigenvalues().minCoeff() <= 0.0) {
    throw InputError(what + " must be positive definite");
  }
}

}  // namespace

StructureCase StructureCase::benchmark(int number) {
  if (number < 1 || number > 4) {
    throw InputError("unknown benchmark case " + std::to_string(number) + ": expected 1, 2, 3 or 4");
  }
  const auto path = data_directory() / "benchmark" / "cases.json";
  const json all = read_json(path);
  const std::string key = "case" + std::to_string(number);
  if (!all.contains(key)) throw InputError(path.string() + ": missing key '" + key + "'");
  const json& c = all.at(key);
  const std::string where = path.string() + " [" + key + "]";
  StructureCase out;
  out.name = std::to_string(number);
  out.mass_kg = matrix3(c, "mass_kg", where);
  out.stiffness_N_per_m = matrix3(c, "stiffness_N_per_m", where);
  out.damping_Ns_per_m = matrix3(c, "damping_Ns_per_m", where);
  out.modal_damping_ratios = vector3(c, "modal_damping_ratios", where);
  return out;
}

StructureCase StructureCase::from_modal_damping(std::string name, const Matrix3& mass_kg,
                                                const Matrix3& stiffness_N_per_m,
                                                const Vector3& modal_damping_ratios) {
  require_spd(mass_kg, "case '" + name + "': mass_kg");
  require_spd(stiffness_N_per_m, "case '" + name + "': stiffness_N_per_m");
  for (int i = 0; i < 3; ++i) {
    const double z = modal_damping_ratios(i);
    if (!(z >= 0.0 && z < 1.0)) {
      throw InputError("case '" + name + "': modal_damping_ratios[" + std::to_string(i + 1) +
                       "] = " + std::to_string(z) + ", expected 0 <= zeta < 1");
    }
  }
  // K φ = ω² M φ; Eigen normalises the eigenvectors so that Φᵀ M Φ = I.
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix3> es(stiffness_N_per_m, mass_kg);
  const Matrix3 phi = es.eigenvectors();
  const Vector3 omega = es.eigenvalues().cwiseSqrt();
  const Vector3 modal_c = 2.0 * modal_damping_ratios.cwiseProduct(omega);
  StructureCase out;
  out.name = std::move(name);
  out.mass_kg = mass_kg;
  out.stiffness_N_per_m = stiffness_N_per_m;
  out.damping_Ns_per_m = mass_kg * phi * modal_c.asDiagonal() * phi.transpose() * mass_kg;
  out.modal_damping_ratios = modal_damping_ratios;
  return out;
}

StructureCase StructureCase::from_json_file(const std::filesystem::path& path) {
  const json c = read_json(path);
  const std::string where = "case file '" + path.string() + "'";
  if (!c.is_object()) throw InputError(where + ": expected one JSON object");
  const Matrix3 m = matrix3(c, "mass_kg", where);
  const Matrix3 k = matrix3(c, "stiffness_N_per_m", where);
  const Vector3 zeta = vector3(c, "modal_damping_ratios", where);
  StructureCase out = from_modal_damping(path.stem().string(), m, k, zeta);
  if (c.contains("damping_Ns_per_m")) out.damping_Ns_per_m = matrix3(c, "damping_Ns_per_m", where);
  return out;
}

StructureCase StructureCase::from_name_or_file(const std::string& name_or_path) {
  if (name_or_path.size() == 1 && name_or_path[0] >= '0' && name_or_path[0] <= '9') {
    return benchmark(name_or_path[0] - '0');
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name_or_path, ec)) {
    throw InputError("unknown case '" + name_or_path + "': expected 1, 2, 3, 4 or a JSON case file");
  }
  return from_json_file(name_or_path);
}

Vector3 StructureCase::natural_frequencies_rad_per_s() const {
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix3> es(stiffness_N_per_m, mass_kg);
  return es.eigenvalues().cwiseSqrt();
}

}  // namespace rths
