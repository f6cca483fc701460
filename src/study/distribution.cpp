#include "rths/study/distribution.hpp"

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <fmt/core.h>

namespace rths {

Distribution Distribution::fixed(double v) {
  Distribution d;
  d.kind = Kind::kFixed;
  d.value = v;
  return d;
}

Distribution Distribution::normal(double mean, double std) {
  Distribution d;
  d.kind = Kind::kNormal;
  d.mean = mean;
  d.std = std;
  return d;
}

double Distribution::quantile(double u) const {
  switch (kind) {
    case Kind::kFixed: return value;
    case Kind::kNormal: return boost::math::quantile(boost::math::normal(mean, std), u);
    case Kind::kUniform: return lower + u * (upper - lower);
    case Kind::kTruncatedNormal: {
      const boost::math::normal n(mean, std);
      const double a = boost::math::cdf(n, lower);
      const double b = boost::math::cdf(n, upper);
      const double x = boost::math::quantile(n, a + u * (b - a));
      return std::clamp(x, lower, upper);
    }
    case Kind::kLognormal: return boost::math::quantile(boost::math::lognormal(mu, sigma), u);
  }
  return value;
}

bool Distribution::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (double v : {value, mean, std, lower, upper, mu, sigma}) {
    if (!std::isfinite(v)) return fail("parameters must be finite");
  }
  switch (kind) {
    case Kind::kFixed: return true;
    case Kind::kNormal:
      if (!(std > 0.0)) return fail(fmt::format("std = {} must be > 0", std));
      return true;
    case Kind::kUniform:
      if (!(upper > lower)) return fail(fmt::format("bounds [{}, {}] are inverted or empty", lower, upper));
      return true;
    case Kind::kTruncatedNormal: {
      if (!(std > 0.0)) return fail(fmt::format("std = {} must be > 0", std));
      if (!(upper > lower)) return fail(fmt::format("bounds [{}, {}] are inverted or empty", lower, upper));
      const boost::math::normal n(mean, std);
      if (!(boost::math::cdf(n, upper) - boost::math::cdf(n, lower) > 1e-12)) {
        return fail("the bounds hold no probability mass of the normal");
      }
      return true;
    }
    case Kind::kLognormal:
      if (!(sigma > 0.0)) return fail(fmt::format("sigma = {} must be > 0", sigma));
      return true;
  }
  return true;
}

std::string Distribution::describe() const {
  switch (kind) {
    case Kind::kFixed: return fmt::format("fixed({})", value);
    case Kind::kNormal: return fmt::format("normal(mean={}, std={})", mean, std);
    case Kind::kUniform: return fmt::format("uniform({}, {})", lower, upper);
    case Kind::kTruncatedNormal:
      return fmt::format("truncated-normal(mean={}, std={}, [{}, {}])", mean, std, lower, upper);
    case Kind::kLognormal: return fmt::format("lognormal(mu={}, sigma={})", mu, sigma);
  }
  return "?";
}

}  // namespace rths
