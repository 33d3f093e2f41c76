#include "ugvwatch/laser/cnn_model.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/common/number_text.hpp"
#include "ugvwatch/laser/model_io.hpp"

namespace ugvwatch::laser {

std::string_view cutout_form_name(CutoutForm form) { return form == CutoutForm::cluster ? "cluster" : "point"; }

struct CnnModel::Network {
  cv::dnn::Net net;
  cv::Mat input;  // count x 1 x 1 x points, reused while the batch does not grow
};

// The network's front is 2-D convolutions with 1 x k kernels over a 1 x points image: OpenCV 4.6
// imports those from ONNX on every build, where its support of 1-D convolutions varies.
std::unique_ptr<CnnModel::Network> CnnModel::open_network(const std::vector<char>& onnx) {
  auto network = std::make_unique<CnnModel::Network>();
  try {
    network->net = cv::dnn::readNetFromONNX(onnx.data(), onnx.size());
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("the ONNX network cannot be read: " + std::string(e.err));
  }
  if (network->net.empty()) throw std::invalid_argument("the ONNX network is empty");
  network->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  network->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return network;
}

CnnModel::CnnModel(CnnModelInfo info, std::vector<char> onnx)
    : info_(std::move(info)), onnx_(std::make_shared<const std::vector<char>>(std::move(onnx))) {
  if (const auto problem = info_.cutout.problem(); !problem.empty()) throw std::invalid_argument(problem);
  if (!std::isfinite(info_.platt.a) || !std::isfinite(info_.platt.b))
    throw std::invalid_argument("platt parameters must be finite");
  if (info_.voting.stride == 0) throw std::invalid_argument("vote stride must be at least 1");
  if (!(std::isfinite(info_.voting.group_radius_m) && info_.voting.group_radius_m > 0.0))
    throw std::invalid_argument("vote group_radius_m must be finite and > 0");
  network_ = open_network(*onnx_);
  // A network that reads the file but does not fit the header fails here, at load, not on the
  // first scan.
  std::vector<float> probe(2 * info_.cutout.points, 0.0F);
  std::vector<float> out(2 * outputs());
  run(probe, 2, out);
  for (float v : out) {
    if (!std::isfinite(v)) throw std::invalid_argument("the network gives a non-finite output on a flat window");
  }
}

CnnModel::CnnModel(const CnnModel& other)
    : info_(other.info_), onnx_(other.onnx_), network_(open_network(*other.onnx_)) {}

CnnModel& CnnModel::operator=(const CnnModel& other) {
  if (this != &other) {
    auto network = open_network(*other.onnx_);
    info_ = other.info_;
    onnx_ = other.onnx_;
    network_ = std::move(network);
  }
  return *this;
}

CnnModel::CnnModel(CnnModel&&) noexcept = default;
CnnModel& CnnModel::operator=(CnnModel&&) noexcept = default;
CnnModel::~CnnModel() = default;

void CnnModel::run(std::span<const float> windows, std::size_t count, std::span<float> out) {
  const std::size_t points = info_.cutout.points;
  if (windows.size() < count * points || out.size() < count * outputs())
    throw std::invalid_argument("CnnModel::run: buffers smaller than the batch");
  if (count == 0) return;
  Network& n = *network_;
  const int shape[] = {static_cast<int>(count), 1, 1, static_cast<int>(points)};
  // cv::Mat over the caller's windows: the network copies its input, so no copy is made here.
  const cv::Mat input(4, shape, CV_32F, const_cast<float*>(windows.data()));
  cv::Mat result;
  try {
    n.net.setInput(input);
    result = n.net.forward();
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("the network cannot run on a batch of " + std::to_string(count) + " windows of " +
                                std::to_string(points) + " points: " + e.err);
  }
  if (result.type() != CV_32F || result.total() != count * outputs()) {
    throw std::invalid_argument("the network gives " + std::to_string(result.total()) + " values for " +
                                std::to_string(count) + " windows, the " +
                                std::string(cutout_form_name(info_.form)) + " form needs " +
                                std::to_string(outputs()) + " per window");
  }
  const cv::Mat flat = result.isContinuous() ? result : result.clone();
  const auto* values = flat.ptr<float>();
  std::copy(values, values + count * outputs(), out.begin());
}

bool operator==(const CnnModel& a, const CnnModel& b) {
  const auto& x = a.info_;
  const auto& y = b.info_;
  return x.form == y.form && x.cutout == y.cutout && x.platt == y.platt && x.voting.stride == y.voting.stride &&
         x.voting.group_radius_m == y.voting.group_radius_m && x.trainer == y.trainer && *a.onnx_ == *b.onnx_;
}

namespace {

class HeaderReader {
 public:
  HeaderReader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& what) const { throw ModelFileError(source_, line_, what); }
  [[noreturn]] void fail_file(const std::string& what) const { throw ModelFileError(source_, 0, what); }
  void next_line() { ++line_; }
  [[nodiscard]] std::size_t line() const { return line_; }

  double number(std::string_view token, std::string_view key) const {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc{} || ptr != token.data() + token.size() || !std::isfinite(v))
      fail(std::string(key) + ": expected a finite number, got " + quote_bytes(token));
    return v;
  }
  std::size_t count(std::string_view token, std::string_view key) const {
    std::size_t v = 0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc{} || ptr != token.data() + token.size())
      fail(std::string(key) + ": expected a non-negative integer, got " + quote_bytes(token));
    return v;
  }

 private:
  std::string source_;
  std::size_t line_ = 0;
};

// The largest network a file may hold: the trainer's are tens of kilobytes, and a corrupt length
// must not make the daemon allocate gigabytes.
constexpr std::size_t kMaxOnnxBytes = 64U << 20U;

}  // namespace

void write_cnn_model(std::ostream& out, const CnnModel& model) {
  const CnnModelInfo& i = model.info();
  out << kCnnModelFileMagic << ' ' << kCnnModelFileVersion << '\n'
      << "form " << cutout_form_name(i.form) << '\n'
      << "cutout_width_m " << shortest_text(i.cutout.width_m) << '\n'
      << "cutout_depth_m " << shortest_text(i.cutout.depth_m) << '\n'
      << "cutout_points " << i.cutout.points << '\n'
      << "platt_a " << shortest_text(i.platt.a) << '\n'
      << "platt_b " << shortest_text(i.platt.b) << '\n';
  if (i.form == CutoutForm::point) {
    out << "vote_stride " << i.voting.stride << '\n'
        << "vote_group_radius_m " << shortest_text(i.voting.group_radius_m) << '\n';
  }
  if (!i.trainer.empty()) out << "trainer " << i.trainer << '\n';
  out << "onnx_bytes " << model.onnx().size() << '\n';
  out.write(model.onnx().data(), static_cast<std::streamsize>(model.onnx().size()));
}

CnnModel read_cnn_model(std::istream& in, std::string_view source_name) {
  HeaderReader r{std::string(source_name)};
  CnnModelInfo info;
  std::optional<std::size_t> onnx_bytes;
  bool form_seen = false;
  bool width_seen = false;
  bool depth_seen = false;
  bool points_seen = false;
  bool platt_a_seen = false;
  bool platt_b_seen = false;
  std::string line;
  while (!onnx_bytes && std::getline(in, line)) {
    r.next_line();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto space = line.find(' ');
    const std::string_view key = std::string_view(line).substr(0, space);
    const std::string_view value = space == std::string::npos ? std::string_view{} : std::string_view(line).substr(space + 1);
    if (r.line() == 1) {
      if (key != kCnnModelFileMagic)
        r.fail("not a laser cnn model (expected '" + std::string(kCnnModelFileMagic) + " 1', got " + quote_bytes(line) + ")");
      if (value != std::to_string(kCnnModelFileVersion))
        r.fail("version " + quote_bytes(value) + " is not supported (this build reads " +
               std::to_string(kCnnModelFileVersion) + ")");
      continue;
    }
    if (line.empty() || line.front() == '#') continue;
    if (key == "form") {
      if (value == "cluster") info.form = CutoutForm::cluster;
      else if (value == "point") info.form = CutoutForm::point;
      else r.fail("form: expected 'cluster' or 'point', got " + quote_bytes(value));
      form_seen = true;
    } else if (key == "cutout_width_m") {
      info.cutout.width_m = r.number(value, key);
      width_seen = true;
    } else if (key == "cutout_depth_m") {
      info.cutout.depth_m = r.number(value, key);
      depth_seen = true;
    } else if (key == "cutout_points") {
      info.cutout.points = r.count(value, key);
      points_seen = true;
    } else if (key == "platt_a") {
      info.platt.a = r.number(value, key);
      platt_a_seen = true;
    } else if (key == "platt_b") {
      info.platt.b = r.number(value, key);
      platt_b_seen = true;
    } else if (key == "vote_stride") {
      info.voting.stride = r.count(value, key);
    } else if (key == "vote_group_radius_m") {
      info.voting.group_radius_m = r.number(value, key);
    } else if (key == "trainer") {
      info.trainer = std::string(value);
    } else if (key == "onnx_bytes") {
      onnx_bytes = r.count(value, key);
      if (*onnx_bytes == 0 || *onnx_bytes > kMaxOnnxBytes)
        r.fail("onnx_bytes: " + std::to_string(*onnx_bytes) + " is outside 1.." + std::to_string(kMaxOnnxBytes));
    } else {
      r.fail("unknown key " + quote_bytes(key));
    }
  }
  if (r.line() == 0) r.fail_file("empty file, not a laser model");
  const auto missing = [&](bool seen, const char* key) {
    if (!seen) r.fail_file("no " + std::string(key) + " before the network");
  };
  if (!onnx_bytes) r.fail_file("file ends after line " + std::to_string(r.line()) + " without 'onnx_bytes'");
  missing(form_seen, "form");
  missing(width_seen, "cutout_width_m");
  missing(depth_seen, "cutout_depth_m");
  missing(points_seen, "cutout_points");
  missing(platt_a_seen, "platt_a");
  missing(platt_b_seen, "platt_b");
  std::vector<char> onnx(*onnx_bytes);
  in.read(onnx.data(), static_cast<std::streamsize>(onnx.size()));
  if (static_cast<std::size_t>(in.gcount()) != onnx.size()) {
    r.fail_file("the network is truncated: " + std::to_string(in.gcount()) + " of " + std::to_string(onnx.size()) +
                " bytes after line " + std::to_string(r.line()));
  }
  if (in.peek() != std::char_traits<char>::eof()) r.fail_file("bytes after the network's " + std::to_string(onnx.size()));
  try {
    return CnnModel(std::move(info), std::move(onnx));
  } catch (const std::invalid_argument& e) {
    r.fail_file(e.what());
  }
}

void save_cnn_model(const std::filesystem::path& path, const CnnModel& model) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ModelFileError(path.string(), 0, "cannot open for writing");
  write_cnn_model(out, model);
  out.flush();
  if (!out) throw ModelFileError(path.string(), 0, "write failed");
}

CnnModel load_cnn_model(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError(path.string(), 0, "cannot open for reading");
  return read_cnn_model(in, path.string());
}

}  // namespace ugvwatch::laser
