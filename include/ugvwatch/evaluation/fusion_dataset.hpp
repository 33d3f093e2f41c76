// Labelled laser clusters with both sensors' opinions, for the fusion part of the paper's evaluation
// (Fotiadis et al. 2013, sections 7.3 and 8.2): every used scan of a simulated scenario goes through
// the laser detector, its camera frame is rendered from the same ground truth (real pedestrians on
// real backgrounds), and every cluster is classified by the vision module with the fixed and with
// the adaptive projection method.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/laser/model.hpp"
#include "ugvwatch/laser/segmentation.hpp"
#include "ugvwatch/vision/frame_synthesis.hpp"
#include "ugvwatch/vision/projection.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/vision/vision_detector.hpp"

namespace ugvwatch::evaluation {

// What one projection method of the vision module made of a cluster.
struct CameraOpinion {
  vision::Visibility visibility = vision::Visibility::behind_camera;
  std::optional<double> p_camera;  // the module's Platt-calibrated P_out; set exactly when seen
  // The SVM score of the window P_out comes from (the fixed window's, or the highest/lowest scoring
  // window of the adaptive search): the input of the uncalibrated mapping of the reliability diagrams.
  double svm_score = 0.0;

  [[nodiscard]] bool seen() const { return p_camera.has_value(); }
};

struct FusionSample {
  int label = -1;            // +1 human, -1 not (sim::label_cluster: most beams from one person)
  double laser_score = 0.0;  // the boosted sum
  double p_laser = 0.0;      // its Platt probability
  double range_m = 0.0;
  std::uint32_t scan = 0;  // index of the scan among the run's used scans
  CameraOpinion fixed;
  CameraOpinion adaptive;

  [[nodiscard]] const CameraOpinion& opinion(config::RoiMethod method) const {
    return method == config::RoiMethod::fixed ? fixed : adaptive;
  }
};

struct FusionRun {
  std::string scene = "gym_moving";  // one of scene_names() (training_scenes.hpp)
  std::uint64_t seed = 101;          // scene seed; the frames' sensor noise is derived from it
  std::size_t scans = 100;
  // Every stride-th scan of the 40 Hz stream: 5 gives the paper's 8 Hz of laser-camera pairs.
  std::size_t stride = 5;
  // Index of the frame background among those the frame synthesizer found (modulo their number).
  std::size_t background = 0;

  [[nodiscard]] std::string describe() const;
};

// What stays the same over the runs: the two detectors and the camera.
struct FusionSetup {
  std::optional<laser::Model> laser_model;  // required
  laser::SegmentationParams segmentation;
  config::CalibrationSettings calibration;
  cv::Size frame_size{752, 480};
  vision::SvmModel svm = vision::default_people_model();
  vision::VisionOptions vision;  // its method is ignored: both methods are run
  // The paper's range of the fixed method (section 7.3): up to where its window still spans the
  // 128 px of the HOG window by Eq. 1 (fixed height x fy / 128: 12.5 m with the default camera)
  // instead of vision.max_range, beyond which the daemon would upsample it.
  bool paper_fixed_range = true;
  std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites;
  std::size_t threads = 0;  // 0: one per hardware thread
};

struct FusionDataset {
  FusionRun run;
  std::size_t scans = 0;
  std::vector<FusionSample> samples;  // in scan order, then by bearing; the same for any thread count
};

// The farthest range the fixed method classifies under `setup` (see paper_fixed_range).
[[nodiscard]] double fixed_method_range_m(const FusionSetup& setup);

// Throws std::invalid_argument for zero scans or stride, an unknown scene, a
// missing model or sprite library, or an invalid vision setup. Reports progress about every tenth
// of the run. Uses its own threads (OpenCV's thread pool is switched off meanwhile, then restored).
[[nodiscard]] FusionDataset build_fusion_dataset(const FusionRun& run, const FusionSetup& setup,
                                                 const ProgressFn& progress = {});

// The SVM score behind a Platt probability: the sigmoid is strictly monotone, so the score is exact
// up to rounding while p lies strictly inside (0, 1); a p of exactly 0 or 1 (|A s + B| beyond about
// 37) gives the score where the sigmoid reaches it. Throws std::invalid_argument when A is 0 or p is
// outside [0, 1].
[[nodiscard]] double score_from_probability(const laser::PlattParams& platt, double probability);

}  // namespace ugvwatch::evaluation
