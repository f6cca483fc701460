#include <catch2/catch.hpp>

#include "rths/error.hpp"
#include "rths/model/numerical_substructure.hpp"
#include "rths/model/structure_case.hpp"

using namespace rths;

TEST_CASE("benchmark cases carry the masses and damping ratios of docs/model.md §1") {
  const double mass[] = {1000.0, 1100.0, 1300.0, 1000.0};
  const double zeta[] = {0.05, 0.04, 0.03, 0.03};
  for (int c = 1; c <= 4; ++c) {
    const auto s = StructureCase::benchmark(c);
    CHECK(s.mass_kg(0, 0) == mass[c - 1]);
    CHECK(s.mass_kg(2, 2) == mass[c - 1]);
    CHECK(s.modal_damping_ratios(1) == zeta[c - 1]);
    CHECK(s.stiffness_N_per_m(0, 0) == Approx(26054883.879603837));
  }
  CHECK_THROWS_AS(StructureCase::benchmark(5), InputError);
}

TEST_CASE("a user-defined case from M, K and modal ratios rebuilds each benchmark case's stored C") {
  for (int c = 1; c <= 4; ++c) {
    const auto s = StructureCase::benchmark(c);
    const auto u = StructureCase::from_modal_damping("u", s.mass_kg, s.stiffness_N_per_m, s.modal_damping_ratios);
    INFO("case " << c);
    // The stored C was built in MATLAB from rounded data (it is not even exactly symmetric):
    // agreement to 1e-4 of its largest entry shows the same modal construction.
    CHECK((u.damping_Ns_per_m - s.damping_Ns_per_m).cwiseAbs().maxCoeff() <
          1e-4 * s.damping_Ns_per_m.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("user-defined cases reject non-physical input with the key named") {
  const auto s = StructureCase::benchmark(1);
  Matrix3 k = s.stiffness_N_per_m;
  k(0, 1) += 1.0;
  REQUIRE_THROWS_WITH(StructureCase::from_modal_damping("bad", s.mass_kg, k, s.modal_damping_ratios),
                      Catch::Contains("stiffness_N_per_m must be symmetric"));
  REQUIRE_THROWS_WITH(StructureCase::from_modal_damping("bad", s.mass_kg, s.stiffness_N_per_m, Vector3(0.05, 1.5, 0.05)),
                      Catch::Contains("modal_damping_ratios[2]"));
  REQUIRE_THROWS_WITH(StructureCase::from_name_or_file("7"), Catch::Contains("unknown benchmark case 7"));
  REQUIRE_THROWS_WITH(StructureCase::from_name_or_file("no-such.json"), Catch::Contains("unknown case 'no-such.json'"));
}

TEST_CASE("the partition subtracts the specimen at DOF 1 only, with c_e from the sampled k_e") {
  const auto s = StructureCase::benchmark(2);
  PlantParameters p;
  p.specimen_stiffness_N_per_m = 1.25e6;
  const NumericalSubstructure n(s, p);
  CHECK(n.mass_kg()(0, 0) == Approx(1100.0 - 29.13));
  CHECK(n.stiffness_N_per_m()(0, 0) == Approx(s.stiffness_N_per_m(0, 0) - 1.25e6));
  CHECK(n.damping_Ns_per_m()(0, 0) == Approx(s.damping_Ns_per_m(0, 0) - 2 * 0.0097 * std::sqrt(1.25e6 * 29.13)));
  CHECK(n.stiffness_N_per_m()(1, 1) == s.stiffness_N_per_m(1, 1));
  CHECK(n.mass_kg()(2, 2) == s.mass_kg(2, 2));
}
