#include "rths/study/sampler.hpp"

#include <Random123/philox.h>
#include <boost/random/sobol.hpp>
#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace rths {
namespace {

constexpr std::uint64_t kPermutationTag = 0x9e3779b97f4a7c15ull;
constexpr std::uint64_t kJitterTag = 0xbf58476d1ce4e5b9ull;
constexpr std::uint64_t kShiftTag = 0x94d049bb133111ebull;

/// Uniform integer in [0, m) from 64 random bits: floor(u·m) with a 53-bit u in [0, 1)
/// (exact in double arithmetic for the design sizes rths allows; bias below m·2⁻⁵³).
std::uint64_t below(std::uint64_t bits, std::uint64_t m) {
  const double u = static_cast<double>(bits >> 11) * 0x1p-53;
  return std::min(m - 1, static_cast<std::uint64_t>(u * static_cast<double>(m)));
}

}  // namespace

std::string_view to_string(SamplingMethod m) {
  switch (m) {
    case SamplingMethod::kMonteCarlo: return "monte-carlo";
    case SamplingMethod::kLatinHypercube: return "latin-hypercube";
    case SamplingMethod::kSobol: return "sobol";
    case SamplingMethod::kSaltelli: return "saltelli";
    case SamplingMethod::kFile: return "file";
  }
  return "monte-carlo";
}

std::optional<SamplingMethod> parse_sampling_method(std::string_view s) {
  if (s == "monte-carlo") return SamplingMethod::kMonteCarlo;
  if (s == "latin-hypercube") return SamplingMethod::kLatinHypercube;
  if (s == "sobol") return SamplingMethod::kSobol;
  if (s == "saltelli") return SamplingMethod::kSaltelli;
  if (s == "file") return SamplingMethod::kFile;
  return std::nullopt;
}

UnitCubeSampler::UnitCubeSampler(SamplingMethod method, std::uint64_t seed, std::uint64_t n,
                                 std::vector<std::uint64_t> dimension_ids)
    : method_(method), seed_(seed), n_(n), ids_(std::move(dimension_ids)) {
  if (method_ == SamplingMethod::kLatinHypercube) {
    for (const std::uint64_t id : ids_) {
      std::vector<std::uint64_t> perm(n_);
      std::iota(perm.begin(), perm.end(), std::uint64_t{0});
      for (std::uint64_t j = n_; j > 1; --j) {  // Fisher–Yates, one counter draw per swap
        const std::uint64_t r = below(counter_bits(seed_ ^ kPermutationTag, j, id), j);
        std::swap(perm[j - 1], perm[r]);
      }
      permutations_.push_back(std::move(perm));
    }
  }
  if (method_ == SamplingMethod::kSobol) {
    for (const std::uint64_t id : ids_) shifts_.push_back(counter_bits(seed_ ^ kShiftTag, 0, id));
  }
}

std::vector<double> UnitCubeSampler::point(std::uint64_t i) const {
  if (i >= n_) throw std::out_of_range("UnitCubeSampler: point index beyond the design size");
  std::vector<double> u(ids_.size());
  if (ids_.empty()) return u;
  switch (method_) {
    case SamplingMethod::kMonteCarlo:
      for (std::size_t d = 0; d < ids_.size(); ++d) u[d] = counter_uniform(seed_, i, ids_[d]);
      break;
    case SamplingMethod::kLatinHypercube:
      for (std::size_t d = 0; d < ids_.size(); ++d) {
        const double jitter = counter_uniform(seed_ ^ kJitterTag, i, ids_[d]);
        u[d] = (static_cast<double>(permutations_[d][i]) + jitter) / static_cast<double>(n_);
      }
      break;
    case SamplingMethod::kSaltelli:
      throw std::logic_error("UnitCubeSampler: use SaltelliDesign for the Saltelli method");
    case SamplingMethod::kFile:
      throw std::logic_error("UnitCubeSampler: a design file's plants are not sampled");
    case SamplingMethod::kSobol: {
      // Boost's engine starts after the all-zero point; point 0 of the sequence is that point,
      // so the first 2^k points of the design form a (t, k, s)-net as Sobol's do.
      boost::random::sobol engine(ids_.size());
      if (i > 0) engine.seed(i - 1);
      for (std::size_t d = 0; d < ids_.size(); ++d) {
        const std::uint64_t x = (i > 0 ? engine() : std::uint64_t{0}) ^ shifts_[d];
        u[d] = (static_cast<double>(x >> 11) + 0.5) * 0x1p-53;
      }
      break;
    }
  }
  return u;
}

namespace {

std::vector<std::uint64_t> sequential_ids(std::size_t n) {
  std::vector<std::uint64_t> ids(n);
  std::iota(ids.begin(), ids.end(), std::uint64_t{1});
  return ids;
}

}  // namespace

SaltelliDesign::SaltelliDesign(std::uint64_t seed, std::uint64_t base_n, std::size_t dimensions)
    : base_n_(base_n), dimensions_(dimensions),
      sobol_(SamplingMethod::kSobol, seed, base_n, sequential_ids(2 * dimensions)) {}

std::vector<double> SaltelliDesign::point(std::uint64_t j) const {
  if (j >= size()) throw std::out_of_range("SaltelliDesign: point index beyond the design");
  const std::uint64_t block = j / base_n_;
  const auto row = sobol_.point(j % base_n_);
  std::vector<double> u(row.begin(), row.begin() + static_cast<long>(dimensions_));  // A
  if (block == 1) {
    std::copy(row.begin() + static_cast<long>(dimensions_), row.end(), u.begin());  // B
  } else if (block >= 2) {
    const std::size_t i = static_cast<std::size_t>(block - 2);
    u[i] = row[dimensions_ + i];  // AB_i
  }
  return u;
}

}  // namespace rths
