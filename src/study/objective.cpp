#include "rths/study/objective.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "rths/error.hpp"
#include "rths/stats/statistics.hpp"

namespace rths {
namespace {

/// A recursive-descent reader of "term (('+'|'-') term)*", term = [number '*'] stat '(' 'J' d ')'.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  std::vector<ObjectiveTerm> terms() {
    std::vector<ObjectiveTerm> out;
    skip_space();
    double sign = 1.0;
    if (peek() == '-') {
      sign = -1.0;
      ++pos_;
    }
    for (;;) {
      ObjectiveTerm t = term();
      t.weight *= sign;
      out.push_back(t);
      skip_space();
      if (pos_ == text_.size()) break;
      if (peek() == '+') sign = 1.0;
      else if (peek() == '-') sign = -1.0;
      else fail("'+', '-' or the end");
      ++pos_;
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(fmt::format("objective '{}': expected {} at character {}; an objective is a statistic ({}) of "
                                 "one criterion ({}), e.g. p95(J4), or a weighted sum such as "
                                 "\"mean(J2) + 0.5*p95(J4)\"",
                                 text_, expected, pos_ + 1, objective_statistics_text(), criterion_range_text()));
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(fmt::format("'{}'", c));
    ++pos_;
  }
  bool number(double& out) {
    skip_space();
    const char* begin = text_.data() + pos_;
    const auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), out);
    if (ec != std::errc() || end == begin) return false;
    pos_ += static_cast<std::size_t>(end - begin);
    return true;
  }
  std::string word() {
    skip_space();
    std::string w;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.')) {
      w += text_[pos_++];
    }
    return w;
  }

  ObjectiveTerm term() {
    ObjectiveTerm t;
    skip_space();
    if (std::isdigit(static_cast<unsigned char>(peek())) || peek() == '.') {
      if (!number(t.weight) || !std::isfinite(t.weight)) fail("a weight");
      expect('*');
    }
    const std::size_t at = pos_;
    const std::string name = word();
    std::string why;
    const auto statistic = parse_statistic(name, &why);
    if (!statistic || !statistic_info(statistic->kind).in_objectives) {
      pos_ = at;
      fail(statistic ? objective_statistics_text() : why);
    }
    t.statistic = *statistic;
    expect('(');
    skip_space();
    const std::size_t name_start = pos_;
    while (pos_ < text_.size() && std::isalnum(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    const auto criterion = parse_criterion(text_.substr(name_start, pos_ - name_start));
    if (!criterion || text_[name_start] != 'J') {
      pos_ = name_start;
      fail("a criterion " + criterion_range_text());
    }
    t.criterion = *criterion;
    expect(')');
    return t;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string ObjectiveTerm::statistic_text() const { return fmt::format("{}(J{})", statistic.name(), criterion + 1); }

Objective Objective::parse(std::string_view text) {
  Objective o;
  o.text_ = std::string(text);
  o.terms_ = Parser(text).terms();
  return o;
}

double Objective::evaluate(std::span<const Criteria> runs) const {
  double total = 0.0;
  std::vector<double> values(runs.size());
  for (const auto& t : terms_) {
    for (std::size_t i = 0; i < runs.size(); ++i) values[i] = runs[i][t.criterion];
    total += t.weight * compute_statistic(t.statistic, values);
  }
  return total;
}

std::vector<int> Objective::criteria() const {
  std::vector<int> out;
  for (const auto& t : terms_) out.push_back(t.criterion);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace rths
