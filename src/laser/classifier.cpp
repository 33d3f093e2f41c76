#include "ugvwatch/laser/classifier.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/laser/model_io.hpp"

namespace ugvwatch::laser {

namespace {

std::string member_kind(const MemberClassifier& m) {
  if (const auto* cnn = std::get_if<CnnModel>(&m)) return "cnn-" + std::string(cutout_form_name(cnn->info().form));
  return "boosted";
}

std::string first_line(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError(path.string(), 0, "cannot open for reading");
  std::string line;
  std::getline(in, line);
  if (in.bad()) throw ModelFileError(path.string(), 0, "read error");
  return line;
}

[[noreturn]] void not_a_model(const std::filesystem::path& path, const std::string& first) {
  throw ModelFileError(path.string(), first.empty() ? 0 : 1,
                       "not a laser model: the first line is " + quote_bytes(first) + ", expected '" +
                           std::string(kModelFileMagic) + " 1', '" + std::string(kCnnModelFileMagic) + " 1' or '" +
                           std::string(kEnsembleFileMagic) + " 1'");
}

MemberClassifier load_member(const std::filesystem::path& path) {
  const std::string first = first_line(path);
  if (first.starts_with(kModelFileMagic)) return load_model(path);
  if (first.starts_with(kCnnModelFileMagic)) return load_cnn_model(path);
  not_a_model(path, first);
}

Ensemble load_ensemble(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError(path.string(), 0, "cannot open for reading");
  Ensemble ensemble;
  std::string line;
  std::size_t line_no = 0;
  double total = 0.0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != std::string(kEnsembleFileMagic) + " 1")
        throw ModelFileError(path.string(), 1, "version " + quote_bytes(line) + " is not supported (this build reads 1)");
      continue;
    }
    if (line.empty() || line.front() == '#') continue;
    const auto fail = [&](const std::string& what) { throw ModelFileError(path.string(), line_no, what); };
    if (!line.starts_with("member ")) fail("expected 'member <weight> <file>', got " + quote_bytes(line));
    const std::string_view rest = std::string_view(line).substr(7);
    const auto space = rest.find(' ');
    if (space == std::string_view::npos || space + 1 >= rest.size()) fail("member: expected a weight and a file");
    double weight = 0.0;
    const auto [ptr, ec] = std::from_chars(rest.data(), rest.data() + space, weight);
    if (ec != std::errc{} || ptr != rest.data() + space || !std::isfinite(weight) || weight <= 0.0)
      fail("member: the weight must be a finite number > 0, got " + quote_bytes(rest.substr(0, space)));
    const std::string file(rest.substr(space + 1));
    const std::filesystem::path member_path = std::filesystem::path(file).is_absolute()
                                                  ? std::filesystem::path(file)
                                                  : path.parent_path() / file;
    try {
      ensemble.members.push_back({weight, load_member(member_path), member_path.string()});
    } catch (const ModelFileError& e) {
      fail(std::string("member ") + quote_bytes(file) + ": " + e.what());
    }
    total += weight;
  }
  if (in.bad()) throw ModelFileError(path.string(), 0, "read error after line " + std::to_string(line_no));
  if (ensemble.members.size() < 2)
    throw ModelFileError(path.string(), 0,
                         "an ensemble needs at least two 'member' lines, the file has " +
                             std::to_string(ensemble.members.size()));
  for (auto& m : ensemble.members) m.weight /= total;
  return ensemble;
}

}  // namespace

std::string classifier_kind(const LaserClassifier& classifier) {
  if (const auto* ensemble = std::get_if<Ensemble>(&classifier)) {
    std::string out = "ensemble(";
    for (std::size_t i = 0; i < ensemble->members.size(); ++i) {
      char weight[16];
      const auto r = std::to_chars(weight, weight + sizeof weight, ensemble->members[i].weight,
                                   std::chars_format::general, 3);
      out += (i == 0 ? "" : ", ") + member_kind(ensemble->members[i].classifier) + " " + std::string(weight, r.ptr);
    }
    return out + ")";
  }
  if (const auto* cnn = std::get_if<CnnModel>(&classifier)) return "cnn-" + std::string(cutout_form_name(cnn->info().form));
  return "boosted";
}

LaserClassifier load_classifier(const std::filesystem::path& path) {
  const std::string first = first_line(path);
  if (first.starts_with(kEnsembleFileMagic)) return load_ensemble(path);
  if (first.starts_with(kModelFileMagic)) return load_model(path);
  if (first.starts_with(kCnnModelFileMagic)) return load_cnn_model(path);
  not_a_model(path, first);
}

}  // namespace ugvwatch::laser
