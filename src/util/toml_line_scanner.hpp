// A line-by-line view of a TOML text that knows where each line starts: at the top level or
// inside a multi-line value. For edits of a study file's text that keep everything else byte for
// byte (rths tune's best study: the text without its [tune] tables).
#pragma once

#include <string>

namespace rths {

/// Tracks where a TOML text's lines stand: a line starts a table header only at the top level,
/// not inside a multi-line array or inline table (whose continuation lines may start with '[')
/// nor inside a multi-line string.
class TomlLineScanner {
 public:
  /// True when the next line starts outside any value (a header or key may begin there).
  bool at_top_level() const { return depth_ == 0 && !in_multiline_string_; }

  /// Moves past one line.
  void feed(const std::string& line) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (in_multiline_string_) {
        if (line.compare(i, 3, delimiter_) == 0) {
          in_multiline_string_ = false;
          i += 2;
        } else if (delimiter_ == "\"\"\"" && line[i] == '\\') {
          ++i;
        }
        continue;
      }
      const char c = line[i];
      if (c == '#') return;  // a comment to the end of the line
      if (c == '"' || c == '\'') {
        const std::string triple(3, c);
        if (line.compare(i, 3, triple) == 0) {
          in_multiline_string_ = true;
          delimiter_ = triple;
          i += 2;
          continue;
        }
        for (++i; i < line.size() && line[i] != c; ++i) {  // a one-line string
          if (c == '"' && line[i] == '\\') ++i;
        }
        continue;
      }
      if (c == '[' || c == '{') ++depth_;
      if ((c == ']' || c == '}') && depth_ > 0) --depth_;
    }
  }

  /// Table headers ("[a]", "[[a.b]]") are not values: a header line leaves the depth at 0.
  void reset_depth() { depth_ = 0; }

 private:
  int depth_ = 0;
  bool in_multiline_string_ = false;
  std::string delimiter_;
};

}  // namespace rths
