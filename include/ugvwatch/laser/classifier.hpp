// The laser classifiers a detector can run: the paper's boosted features (model.hpp), the cutout
// network (cnn_model.hpp), or a weighted mean of their probabilities (an ensemble: the two err on
// different objects, docs/evaluation.md). A model file says which it is on its first line, so the
// daemon loads any of them from `laser_model.path` without being told (docs/laser.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ugvwatch/laser/cnn_model.hpp"
#include "ugvwatch/laser/model.hpp"

namespace ugvwatch::laser {

inline constexpr std::string_view kEnsembleFileMagic = "ugvwatch-laser-ensemble";

using MemberClassifier = std::variant<Model, CnnModel>;

struct EnsembleMember {
  double weight = 0.0;  // > 0; an ensemble's weights sum to 1
  MemberClassifier classifier;
  std::string file;  // where it was read: as the ensemble file names it, relative to that file's directory
};

// P_laser = sum of weight * member's P_laser; the score is its logit.
struct Ensemble {
  std::vector<EnsembleMember> members;
};

using LaserClassifier = std::variant<Model, CnnModel, Ensemble>;

// "boosted", "cnn-cluster", "cnn-point" or "ensemble(boosted 0.5, cnn-cluster 0.5)": how logs and
// reports name the kind.
[[nodiscard]] std::string classifier_kind(const LaserClassifier& classifier);

// Reads a boosted, a cutout-network or an ensemble model file, told apart by its first line. An
// ensemble file lists its members, each a boosted or network model file named relative to the
// ensemble file's directory:
//   ugvwatch-laser-ensemble 1
//   member <weight> <file>     (two or more lines; weights > 0, divided by their sum)
// Throws ModelFileError (model_io.hpp) naming the file, the line and what is wrong.
[[nodiscard]] LaserClassifier load_classifier(const std::filesystem::path& path);

}  // namespace ugvwatch::laser
