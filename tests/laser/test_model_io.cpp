#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>

#include "random.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/laser/training.hpp"

using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

namespace {

Model trained_model() {
  ugvwatch::laser::testing::Random rng(21);
  FeatureMatrix x(63);
  std::vector<int> y;
  std::vector<double> row(63);
  for (int i = 0; i < 600; ++i) {
    for (double& v : row) v = rng.normal();
    const bool positive = row[5] + 0.5 * row[40] > 0.3;
    x.append_row(row);
    y.push_back(positive ? 1 : -1);
  }
  return train_model(x, y);
}

std::string to_text(const Model& m) {
  std::ostringstream out;
  write_model(out, m);
  return out.str();
}

Model from_text(const std::string& text) {
  std::istringstream in(text);
  return read_model(in, "test.model");
}

// The text with line `n` (1-based) replaced, or removed when `replacement` is null.
std::string edit_line(const std::string& text, std::size_t n, const char* replacement) {
  std::istringstream in(text);
  std::string line, out;
  for (std::size_t i = 1; std::getline(in, line); ++i) {
    if (i == n) {
      if (replacement) out += std::string(replacement) + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

std::size_t error_line(const std::string& text) {
  try {
    (void)from_text(text);
  } catch (const ModelFileError& e) {
    return e.line();
  }
  FAIL("no ModelFileError");
  return 0;
}

}  // namespace

TEST_CASE("laser: a model survives a round trip through its file exactly", "[laser][model_io]") {
  const Model m = trained_model();
  const std::string text = to_text(m);
  CHECK(text.rfind("ugvwatch-laser-model 1\nfeature_set proposed\nrounds 20\n", 0) == 0);
  const Model back = from_text(text);
  CHECK(back == m);
  CHECK(to_text(back) == text);

  const ugvwatch::testing::TempDir dir;
  const auto path = dir.path() / "laser.model";
  save_model(path, m);
  CHECK(load_model(path) == m);
}

TEST_CASE("laser: a hand-written model file reads as written", "[laser][model_io]") {
  const Model m = from_text(
      "ugvwatch-laser-model 1\n"
      "# comments and blank lines are ignored\n"
      "\n"
      "feature_set basis\n"
      "rounds 2\n"
      "platt_a -1.78\n"
      "platt_b -0.067\n"
      "used_features 3 7\n"
      "weak split 3 0.25 leaf -1 leaf 1.5\n"
      "weak split 7 2 split 3 0.1 leaf 0.5 leaf -0.5 leaf 2\n");
  CHECK(m.feature_set() == FeatureSet::basis);
  CHECK(m.platt() == PlattParams{-1.78, -0.067});
  std::vector<double> x(13, 0.0);
  x[3] = 0.2;
  x[7] = 1.0;
  CHECK(m.score(x) == Approx(-1.0 - 0.5));
  x[7] = 3.0;
  CHECK(m.score(x) == Approx(-1.0 + 2.0));
}

TEST_CASE("laser: a corrupt model file is an error naming the line and the problem", "[laser][model_io]") {
  const std::string good = to_text(trained_model());
  // Lines: 1 magic, 2 feature_set, 3 rounds, 4 platt_a, 5 platt_b, 6 used_features, 7.. weak.
  struct Case {
    std::string text;
    std::size_t line;
    const char* message;
  };
  const Case cases[] = {
      {"", 0, "empty file"},
      {edit_line(good, 1, "ugvwatch-vision-model 1"), 1, "not a laser model file"},
      {edit_line(good, 1, "ugvwatch-laser-model 2"), 1, "unsupported model file version 2"},
      {edit_line(good, 2, "feature_set everything"), 2, "unknown feature_set 'everything'"},
      {edit_line(good, 3, "rounds twenty"), 3, "rounds: expected a non-negative integer"},
      {edit_line(good, 4, "platt_a nan"), 4, "platt_a: expected a finite number, got 'nan'"},
      {edit_line(good, 4, "platt_a"), 4, "takes exactly one value"},
      {edit_line(good, 5, "platt_c 1"), 5, "unknown key 'platt_c'"},
      {edit_line(good, 6, "used_features 1 2 3"), 6, "used_features lists 1 2 3 but the weak learners read"},
      {edit_line(good, 7, "weak split 70 0.5 leaf 1 leaf 2"), 7,
       "split feature 70 is outside the feature set"},
      {edit_line(good, 7, "weak split 3 0.5 leaf 1"), 7, "line ends where 'leaf' or 'split' was expected"},
      {edit_line(good, 7, "weak leaf 1 leaf 2"), 7, "unexpected 'leaf' after a complete tree"},
      {edit_line(good, 7, "weak leaf 1e999"), 7, "leaf value: expected a finite number"},
      {edit_line(good, 8, "platt_b 0"), 8, "'platt_b' given twice"},
      {edit_line(good, 26, nullptr), 0, "with 19 weak learners, rounds says 20 (truncated?)"},
      {good + "weak leaf 0\n", 27, "more weak learners than rounds"},
      {edit_line(good, 2, nullptr), 6, "weak learner before 'feature_set'"},
      {"ugvwatch-laser-model 1\nfeature_set basis\n", 0, "file ends after line 2 without 'rounds'"},
  };
  for (const Case& c : cases) {
    INFO("expected: " << c.message);
    CHECK_THROWS_WITH(from_text(c.text), Contains(c.message));
    CHECK(error_line(c.text) == c.line);
  }
  CHECK_THROWS_WITH(from_text(edit_line(good, 4, "platt_a x")), Contains("test.model:4: "));
  CHECK_THROWS_WITH(from_text(good.substr(0, good.size() - 1)),
                    Contains("no end of line: the file is truncated"));
  CHECK_THROWS_WITH(load_model("/nonexistent/dir/laser.model"), Contains("cannot open"));
}

TEST_CASE("laser: every truncation of a model file is an error", "[laser][model_io]") {
  const std::string good = to_text(trained_model());
  std::size_t errors = 0;
  for (std::size_t length = 0; length < good.size(); ++length) {
    try {
      (void)from_text(good.substr(0, length));
    } catch (const ModelFileError&) {
      ++errors;
    }
  }
  CHECK(errors == good.size());
}
