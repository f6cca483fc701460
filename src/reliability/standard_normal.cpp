#include "rths/reliability/standard_normal.hpp"

#include <boost/math/distributions/normal.hpp>

#include "rths/stats/counter_random.hpp"

namespace rths {

double normal_cdf(double x) { return boost::math::cdf(boost::math::normal(), x); }

double normal_upper_tail(double x) { return boost::math::cdf(boost::math::complement(boost::math::normal(), x)); }

double normal_quantile(double p) { return boost::math::quantile(boost::math::normal(), p); }

double counter_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return normal_quantile(counter_uniform(seed, a, b));
}

}  // namespace rths
