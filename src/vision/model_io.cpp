// Vision model file (docs/vision.md):
//   ugvwatch-vision-model 1
//   window <width> <height>          (64 128: the paper's HOG window)
//   bias <b>
//   platt <A> <B>
//   true_negative_rate <p>
//   weights <count>
//   <count numbers, any number per line>
//   end
// Blank lines and lines starting with '#' are ignored after the first line.
#include "ugvwatch/vision/model_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <vector>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/common/number_text.hpp"
#include "ugvwatch/vision/hog_classifier.hpp"

namespace ugvwatch::vision {
namespace {

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

class Reader {
 public:
  Reader(std::istream& in, std::string_view source) : in_(in), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const { throw VisionModelError(source_, line_, what); }
  [[noreturn]] void fail_file(const std::string& what) const { throw VisionModelError(source_, 0, what); }

  // The next line that is not blank or a comment, split into tokens; empty at the end of the file.
  std::vector<std::string_view> next() {
    while (std::getline(in_, text_)) {
      ++line_;
      auto tokens = split_tokens(text_);
      if (tokens.empty() || tokens.front().front() == '#') continue;
      return tokens;
    }
    return {};
  }
  bool raw_line(std::string& out) {
    if (!std::getline(in_, out)) return false;
    ++line_;
    return true;
  }

  template <typename T>
  T number(std::string_view token, std::string_view what) const {
    T v{};
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc{} || ptr != token.data() + token.size()) {
      fail(std::string(what) + ": expected a number, got " + quote_bytes(token));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v))
        fail(std::string(what) + ": expected a finite number, got " + quote_bytes(token));
    }
    return v;
  }

  void expect_count(const std::vector<std::string_view>& tokens, std::size_t count) const {
    if (tokens.size() != count + 1) {
      fail(quote_bytes(tokens.front()) + " takes " + std::to_string(count) + " value" +
           (count == 1 ? "" : "s") + ", got " + std::to_string(tokens.size() - 1));
    }
  }

  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::istream& in_;
  std::string source_;
  std::string text_;
  std::size_t line_ = 0;
};

}  // namespace

VisionModelError::VisionModelError(const std::string& source, std::size_t line, const std::string& what)
    : std::runtime_error(line > 0 ? source + ":" + std::to_string(line) + ": " + what : source + ": " + what),
      line_(line) {}

void write_svm_model(std::ostream& out, const SvmModel& model) {
  validate(model);
  out << kVisionModelMagic << ' ' << kVisionModelVersion << '\n';
  out << "window " << hog_window_size.width << ' ' << hog_window_size.height << '\n';
  out << "bias " << shortest_text(model.bias) << '\n';
  out << "platt " << shortest_text(model.platt.a) << ' ' << shortest_text(model.platt.b) << '\n';
  out << "true_negative_rate " << shortest_text(model.true_negative_rate) << '\n';
  out << "weights " << model.weights.size() << '\n';
  // One line per HOG cell histogram (nine orientation bins) keeps the file readable.
  for (std::size_t i = 0; i < model.weights.size(); ++i) {
    out << shortest_text(model.weights[i])
        << ((i + 1) % hog_bins == 0 || i + 1 == model.weights.size() ? '\n' : ' ');
  }
  out << "end\n";
}

SvmModel read_svm_model(std::istream& in, std::string_view source_name) {
  Reader reader(in, source_name);
  std::string first;
  const std::string magic = std::string(kVisionModelMagic) + " " + std::to_string(kVisionModelVersion);
  if (!reader.raw_line(first)) reader.fail_file("empty file, expected " + quote_bytes(magic) + " on the first line");
  if (!first.empty() && first.back() == '\r') first.pop_back();
  const auto head = split_tokens(first);
  if (head.size() != 2 || head[0] != kVisionModelMagic)
    reader.fail("not a vision model file: expected " + quote_bytes(magic) + ", got " + quote_bytes(first));
  if (head[1] != std::to_string(kVisionModelVersion))
    reader.fail("unsupported vision model version '" + std::string(head[1]) + "' (this build reads " +
                std::to_string(kVisionModelVersion) + ")");

  SvmModel model;
  std::optional<double> bias, platt_a, platt_b, tnr;
  bool window_seen = false;
  bool weights_seen = false;
  bool end_seen = false;
  while (true) {
    const auto tokens = reader.next();
    if (tokens.empty()) break;
    const std::string_view key = tokens.front();
    const auto once = [&](bool seen) {
      if (seen) reader.fail(quote_bytes(key) + " given twice");
    };
    if (end_seen) reader.fail("unexpected " + quote_bytes(key) + " after 'end'");
    if (key == "window") {
      once(window_seen);
      reader.expect_count(tokens, 2);
      const int w = reader.number<int>(tokens[1], "window width");
      const int h = reader.number<int>(tokens[2], "window height");
      if (w != hog_window_size.width || h != hog_window_size.height)
        reader.fail("window " + std::to_string(w) + " x " + std::to_string(h) + " is not supported (only " +
                    std::to_string(hog_window_size.width) + " " + std::to_string(hog_window_size.height) +
                    ")");
      window_seen = true;
    } else if (key == "bias") {
      once(bias.has_value());
      reader.expect_count(tokens, 1);
      bias = reader.number<double>(tokens[1], "bias");
    } else if (key == "platt") {
      once(platt_a.has_value());
      reader.expect_count(tokens, 2);
      platt_a = reader.number<double>(tokens[1], "platt A");
      platt_b = reader.number<double>(tokens[2], "platt B");
    } else if (key == "true_negative_rate") {
      once(tnr.has_value());
      reader.expect_count(tokens, 1);
      tnr = reader.number<double>(tokens[1], "true_negative_rate");
      if (!(*tnr > 0.0 && *tnr < 1.0))
        reader.fail("true_negative_rate must lie in (0, 1), got " + shortest_text(*tnr));
    } else if (key == "weights") {
      once(weights_seen);
      reader.expect_count(tokens, 1);
      const auto count = reader.number<std::size_t>(tokens[1], "weights count");
      if (count != hog_descriptor_size)
        reader.fail("weights count " + std::to_string(count) + " is not the HOG descriptor size " +
                    std::to_string(hog_descriptor_size));
      model.weights.reserve(count);
      while (model.weights.size() < count) {
        const auto values = reader.next();
        if (values.empty())
          reader.fail("file ends after " + std::to_string(model.weights.size()) + " of " +
                      std::to_string(count) + " weights");
        for (const auto token : values) {
          if (model.weights.size() == count)
            reader.fail("more than " + std::to_string(count) + " weights (found '" + std::string(token) +
                        "')");
          model.weights.push_back(
              reader.number<float>(token, "weight " + std::to_string(model.weights.size())));
        }
      }
      weights_seen = true;
    } else if (key == "end") {
      reader.expect_count(tokens, 0);
      end_seen = true;
    } else {
      reader.fail("unknown key " + quote_bytes(key));
    }
  }
  const auto require = [&](bool present, const char* what) {
    if (!present) reader.fail_file(std::string("missing '") + what + "'");
  };
  require(window_seen, "window");
  require(bias.has_value(), "bias");
  require(platt_a.has_value(), "platt");
  require(tnr.has_value(), "true_negative_rate");
  require(weights_seen, "weights");
  require(end_seen, "end (the file is truncated)");
  model.bias = *bias;
  model.platt = {*platt_a, *platt_b};
  model.true_negative_rate = *tnr;
  return model;
}

void save_svm_model(const std::filesystem::path& path, const SvmModel& model) {
  std::ofstream out(path);
  if (!out) throw VisionModelError(path.string(), 0, "cannot open for writing");
  write_svm_model(out, model);
  out.flush();
  if (!out) throw VisionModelError(path.string(), 0, "write failed");
}

SvmModel load_svm_model_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw VisionModelError(path.string(), 0, "cannot open for reading");
  return read_svm_model(in, path.string());
}

}  // namespace ugvwatch::vision
