#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>

#include "rths/control/kalman_gain.hpp"
#include "rths/control/smc_controller.hpp"
#include "rths/types.hpp"

using namespace rths;

namespace {

Eigen::Matrix2d smc_a() {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -54290.0, -221.64;
  return a;
}

/// The law of docs/model.md §6 written out by hand for one evaluation.
struct Expected {
  double u, phi_rate, e;
};
Expected law_by_hand(double xd, double vd, double ad, const std::vector<double>& xc, bool boundary_layer) {
  const double b = 221.64, c = 54290.0, lambda = 188.0, eta = 0.1;
  const double bt = 0.36 * b, ct = 0.1 * c;
  const double x1d = 2 * xd - xc[0], x2d = 2 * vd - xc[1], dx2d = 2 * ad - xc[2];
  const double h1 = xc[3], h2 = xc[4], phi = xc[5];
  const double ubar = b * h2 + c * h1 + dx2d - lambda * (h2 - x2d);
  const double k = bt * std::abs(h2) + ct * std::abs(h1) + eta;
  const double e = h2 - x2d + lambda * (h1 - x1d);
  const double sign = e > 0 ? 1.0 : (e < 0 ? -1.0 : 0.0);
  if (!boundary_layer) return {ubar - k * sign, 0.0, e};
  const double phi_rate = bt * std::abs(x2d) + ct * std::abs(x1d) + eta - lambda * phi;
  const double kbar = k - phi_rate;
  const double sat = std::abs(e) >= phi ? sign : e / phi;
  return {ubar - kbar * sat, phi_rate, e};
}

}  // namespace

TEST_CASE("the SMC law with and without boundary layer") {
  const ControllerContext ctx{kDt_s, {}};
  for (bool bl : {true, false}) {
    SmcController::Options o;
    o.boundary_layer = bl;
    const SmcController smc(ctx, o);
    // Outside the layer (|E| ≥ Φ) and inside it (|E| < Φ).
    const std::vector<std::vector<double>> states = {
        {1e-3, 2e-2, 0.5, 9e-4, 1.5e-2, 1e-4, 3.0},
        {1e-3, 2e-2, 0.5, 1.0e-3, 2.0e-2, 5.0, -2.0},
    };
    for (const auto& xc : states) {
      const ControllerInputs in{0.1, 1.1e-3, 2.5e-2, 0.4, 1.02e-3, 100.0};
      const Expected want = law_by_hand(in.x_d_m, in.v_d_mps, in.a_d_mps2, xc, bl);
      const auto got = smc.law(in, xc);
      INFO("boundary layer " << bl << ", E " << want.e << ", phi " << xc[5]);
      CHECK(got.u == Approx(want.u).epsilon(1e-13));
      CHECK(got.phi_rate == Approx(want.phi_rate).margin(1e-15));
      CHECK(got.e == Approx(want.e).epsilon(1e-13));
      std::vector<double> d(7);
      const double y_gc = smc.evaluate(in, xc, {}, d);
      const double ratio = 2.1072e-2 / 1.0595e-4;
      CHECK(y_gc == Approx((ratio * want.u + (1 - ratio) * xc[6]) / 53354.0).epsilon(1e-13));
      CHECK(d[0] == Approx((in.x_d_m - xc[0]) / kDt_s));
      CHECK(d[3] == Approx(xc[4]));  // L = 0 at Q = 0: x̂1' = x̂2
      CHECK(d[4] == Approx(-54290.0 * xc[3] - 221.64 * xc[4] + want.u));
      CHECK(d[5] == Approx(want.phi_rate).margin(1e-15));
      CHECK(d[6] == Approx((want.u - xc[6]) / 1.0595e-4));
    }
  }
  // Inside the layer the two modes give different commands.
  const std::vector<double> inside = {1e-3, 2e-2, 0.5, 1.0e-3, 2.0e-2, 5.0, -2.0};
  CHECK(law_by_hand(1.1e-3, 2.5e-2, 0.4, inside, true).u != law_by_hand(1.1e-3, 2.5e-2, 0.4, inside, false).u);
}

TEST_CASE("the Kalman gain satisfies the Riccati equation and is zero at Q = 0") {
  const Eigen::Vector2d b(0.0, 1.0);
  const Eigen::RowVector2d c(1.0, 0.0);
  const double r = 2.56e-10;
  const auto zero = steady_state_kalman_gain(smc_a(), b, c, 0.0, r);
  CHECK(zero.gain.norm() == 0.0);
  for (double q : {1e-6, 1.0, 1e4, 1e8}) {
    const auto k = steady_state_kalman_gain(smc_a(), b, c, q, r);
    const Eigen::Matrix2d res = kalman_riccati_residual(smc_a(), b, c, q, r, k.covariance);
    const double scale = (k.covariance * c.transpose() * c * k.covariance / r).norm() + q;
    INFO("Q = " << q << " L = " << k.gain.transpose() << " residual " << res.norm() << " scale " << scale);
    CHECK(res.norm() < 1e-9 * scale);
    CHECK(k.gain(0) > 0.0);
    // P is symmetric positive semi-definite and A − L C is stable.
    CHECK(k.covariance(0, 1) == Approx(k.covariance(1, 0)));
    CHECK(k.covariance.determinant() >= -1e-12 * k.covariance.norm() * k.covariance.norm());
    const Eigen::Matrix2d closed = smc_a() - k.gain * c;
    CHECK((closed.eigenvalues().real().array() < 0.0).all());
  }
  CHECK_THROWS(steady_state_kalman_gain(smc_a(), b, c, -1.0, r));
  CHECK_THROWS(steady_state_kalman_gain(smc_a(), b, c, 1.0, 0.0));
  // Q = 0 holds P = 0 only for a Hurwitz A: eigenvalues on or right of the imaginary axis are
  // refused (a zero, a positive real pair, a complex pair on the axis, one of each sign).
  Eigen::Matrix2d rigid, growing, undamped, saddle;
  rigid << 0.0, 1.0, 0.0, -3.0;
  growing << 0.0, 1.0, -2.0, 3.0;
  undamped << 0.0, 1.0, -4.0, 0.0;
  saddle << 0.0, 1.0, 2.0, -1.0;
  for (const Eigen::Matrix2d& a : {rigid, growing, undamped, saddle}) {
    INFO("A = " << a << ", eigenvalues " << a.eigenvalues().transpose());
    CHECK_THROWS_WITH(steady_state_kalman_gain(a, b, c, 0.0, r), Catch::Contains("Hurwitz"));
  }
  Eigen::Matrix2d damped;
  damped << 0.0, 1.0, -4.0, -0.1;
  CHECK(steady_state_kalman_gain(damped, b, c, 0.0, r).gain.norm() == 0.0);
}

TEST_CASE("SMC options are validated with the option named") {
  SmcController::Options o;
  o.lambda_per_s = 0.0;
  std::string why;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("lambda"));
  o = {};
  o.kalman_q = -2.0;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("kalman_q"));
}
