// Model file format (docs/laser.md):
//   ugvwatch-laser-model 1
//   feature_set <basis|basis_dist|proposed|proposed_context>
//   rounds <T>
//   platt_a <A>
//   platt_b <B>
//   used_features <i> <i> ...
//   weak <tree>            (T lines; tree := leaf <value> | split <feature> <threshold> <tree> <tree>)
// Blank lines and lines starting with '#' are ignored.
#include "ugvwatch/laser/model_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/common/number_text.hpp"

namespace ugvwatch::laser {
namespace {

constexpr int kMaxTreeDepth = 32;

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

class LineParser {
 public:
  LineParser(std::string source, std::size_t line) : source_(std::move(source)), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const { throw ModelFileError(source_, line_, what); }

  double number(std::string_view token, std::string_view what) const {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc{} || ptr != token.data() + token.size() || !std::isfinite(v)) {
      fail(std::string(what) + ": expected a finite number, got " + quote_bytes(token));
    }
    return v;
  }

  std::size_t count(std::string_view token, std::string_view what) const {
    std::size_t v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc{} || ptr != token.data() + token.size()) {
      fail(std::string(what) + ": expected a non-negative integer, got " + quote_bytes(token));
    }
    return v;
  }

 private:
  std::string source_;
  std::size_t line_;
};

class TreeParser {
 public:
  TreeParser(const LineParser& line, std::span<const std::string_view> tokens, std::size_t feature_limit)
      : line_(line), tokens_(tokens), feature_limit_(feature_limit) {}

  std::vector<TreeNode> parse() {
    parse_node(0);
    if (pos_ != tokens_.size()) {
      line_.fail("weak learner: unexpected '" + std::string(tokens_[pos_]) + "' after a complete tree");
    }
    return std::move(nodes_);
  }

 private:
  std::string_view next(std::string_view expected) {
    if (pos_ >= tokens_.size())
      line_.fail("weak learner: line ends where " + std::string(expected) + " was expected");
    return tokens_[pos_++];
  }

  void parse_node(int depth) {
    if (depth > kMaxTreeDepth) line_.fail("weak learner: tree deeper than " + std::to_string(kMaxTreeDepth));
    const std::string_view kind = next("'leaf' or 'split'");
    const std::size_t index = nodes_.size();
    nodes_.emplace_back();
    if (kind == "leaf") {
      nodes_[index].value = line_.number(next("a leaf value"), "leaf value");
      return;
    }
    if (kind != "split")
      line_.fail("weak learner: expected 'leaf' or 'split', got " + quote_bytes(kind));
    const std::size_t feature = line_.count(next("a feature index"), "split feature");
    if (feature >= feature_limit_) {
      line_.fail("weak learner: split feature " + std::to_string(feature) + " is outside the feature set (" +
                 std::to_string(feature_limit_) + " features)");
    }
    nodes_[index].feature = static_cast<std::int32_t>(feature);
    nodes_[index].threshold = line_.number(next("a split threshold"), "split threshold");
    nodes_[index].left = static_cast<std::int32_t>(nodes_.size());
    parse_node(depth + 1);
    nodes_[index].right = static_cast<std::int32_t>(nodes_.size());
    parse_node(depth + 1);
  }

  const LineParser& line_;
  std::span<const std::string_view> tokens_;
  std::size_t feature_limit_;
  std::size_t pos_ = 0;
  std::vector<TreeNode> nodes_;
};

void write_tree(std::ostream& out, const std::vector<TreeNode>& nodes, std::size_t n) {
  const TreeNode& node = nodes[n];
  if (node.is_leaf()) {
    out << " leaf " << shortest_text(node.value);
    return;
  }
  out << " split " << node.feature << ' ' << shortest_text(node.threshold);
  write_tree(out, nodes, static_cast<std::size_t>(node.left));
  write_tree(out, nodes, static_cast<std::size_t>(node.right));
}

std::string join(const std::vector<std::size_t>& v) {
  std::string s;
  for (const std::size_t x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s.empty() ? "(none)" : s;
}

}  // namespace

ModelFileError::ModelFileError(const std::string& source, std::size_t line, const std::string& what)
    : std::runtime_error(line == 0 ? source + ": " + what
                                   : source + ":" + std::to_string(line) + ": " + what),
      line_(line) {}

void write_model(std::ostream& out, const Model& model) {
  out << kModelFileMagic << ' ' << kModelFileVersion << '\n';
  out << "feature_set " << to_string(model.feature_set()) << '\n';
  out << "rounds " << model.classifier().learners().size() << '\n';
  out << "platt_a " << shortest_text(model.platt().a) << '\n';
  out << "platt_b " << shortest_text(model.platt().b) << '\n';
  out << "used_features";
  for (const std::size_t f : model.used_features().indices()) out << ' ' << f;
  out << '\n';
  for (const WeakLearner& learner : model.classifier().learners()) {
    out << "weak";
    write_tree(out, learner.nodes(), 0);
    out << '\n';
  }
}

Model read_model(std::istream& in, std::string_view source_name) {
  const std::string source(source_name);
  std::string text;
  std::size_t line_no = 0;
  std::optional<FeatureSet> feature_set;
  std::optional<std::size_t> rounds;
  std::optional<double> platt_a;
  std::optional<double> platt_b;
  std::optional<std::vector<std::size_t>> used;
  std::size_t used_line = 0;
  std::vector<WeakLearner> learners;
  bool magic_seen = false;

  while (std::getline(in, text)) {
    ++line_no;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const LineParser line(source, line_no);
    // A writer always ends lines; a last line without one was cut short, maybe inside a number.
    if (in.eof()) line.fail("no end of line: the file is truncated");
    const std::vector<std::string_view> tokens = split_tokens(text);
    if (!magic_seen) {
      if (tokens.empty() || tokens[0] != kModelFileMagic) {
        line.fail("not a laser model file: the first line must be '" + std::string(kModelFileMagic) + " " +
                  std::to_string(kModelFileVersion) + "'");
      }
      if (tokens.size() != 2) line.fail("the first line must be '<magic> <version>'");
      const std::size_t version = line.count(tokens[1], "version");
      if (version != static_cast<std::size_t>(kModelFileVersion)) {
        line.fail("unsupported model file version " + std::to_string(version) + " (this build reads " +
                  std::to_string(kModelFileVersion) + ")");
      }
      magic_seen = true;
      continue;
    }
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    const auto once = [&](bool already) {
      if (already) line.fail(quote_bytes(key) + " given twice");
      if (!learners.empty()) line.fail(quote_bytes(key) + " after the first weak learner");
    };
    const auto single_value = [&]() {
      if (tokens.size() != 2) line.fail(quote_bytes(key) + " takes exactly one value");
      return tokens[1];
    };
    if (key == "feature_set") {
      once(feature_set.has_value());
      feature_set = parse_feature_set(single_value());
      if (!feature_set) {
        line.fail("unknown feature_set '" + std::string(tokens[1]) +
                  "' (expected basis, basis_dist or proposed)");
      }
    } else if (key == "rounds") {
      once(rounds.has_value());
      rounds = line.count(single_value(), "rounds");
      if (*rounds == 0) line.fail("rounds must be at least 1");
    } else if (key == "platt_a") {
      once(platt_a.has_value());
      platt_a = line.number(single_value(), "platt_a");
    } else if (key == "platt_b") {
      once(platt_b.has_value());
      platt_b = line.number(single_value(), "platt_b");
    } else if (key == "used_features") {
      once(used.has_value());
      used.emplace();
      used_line = line_no;
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        const std::size_t f = line.count(tokens[i], "used_features");
        if (!used->empty() && f <= used->back()) line.fail("used_features must be strictly increasing");
        used->push_back(f);
      }
    } else if (key == "weak") {
      const char* absent = !feature_set ? "feature_set"
                           : !rounds    ? "rounds"
                           : !platt_a   ? "platt_a"
                           : !platt_b   ? "platt_b"
                           : !used      ? "used_features"
                                        : nullptr;
      if (absent) line.fail(std::string("weak learner before '") + absent + "'");
      if (learners.size() == *rounds)
        line.fail("more weak learners than rounds (" + std::to_string(*rounds) + ")");
      TreeParser parser(line, std::span(tokens).subspan(1), feature_count(*feature_set));
      try {
        learners.emplace_back(parser.parse());
      } catch (const std::invalid_argument& e) {
        line.fail(e.what());
      }
    } else {
      line.fail("unknown key " + quote_bytes(key));
    }
  }
  if (in.bad()) throw ModelFileError(source, 0, "read error after line " + std::to_string(line_no));
  if (!magic_seen) throw ModelFileError(source, 0, "empty file, not a laser model");
  const auto missing = [&](const char* key) {
    throw ModelFileError(source, 0,
                         "file ends after line " + std::to_string(line_no) + " without " + quote_bytes(key));
  };
  if (!feature_set) missing("feature_set");
  if (!rounds) missing("rounds");
  if (!platt_a) missing("platt_a");
  if (!platt_b) missing("platt_b");
  if (!used) missing("used_features");
  if (learners.size() != *rounds) {
    throw ModelFileError(source, 0,
                         "file ends after line " + std::to_string(line_no) + " with " +
                             std::to_string(learners.size()) + " weak learners, rounds says " +
                             std::to_string(*rounds) + " (truncated?)");
  }
  Model model(*feature_set, BoostedClassifier(std::move(learners)), PlattParams{*platt_a, *platt_b});
  const std::vector<std::size_t> actual = model.used_features().indices();
  if (actual != *used) {
    throw ModelFileError(
        source, used_line,
        "used_features lists " + join(*used) + " but the weak learners read " + join(actual));
  }
  return model;
}

void save_model(const std::filesystem::path& path, const Model& model) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ModelFileError(path.string(), 0, "cannot open for writing");
  write_model(out, model);
  out.flush();
  if (!out) throw ModelFileError(path.string(), 0, "write failed");
}

Model load_model(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError(path.string(), 0, "cannot open for reading");
  return read_model(in, path.string());
}

}  // namespace ugvwatch::laser
