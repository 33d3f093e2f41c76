#include "ugvwatch/evaluation/fusion_dataset.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <thread>

#include "ugvwatch/evaluation/training_scenes.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/sim/random.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

namespace ugvwatch::evaluation {

namespace {

// OpenCV's thread count is process-wide; the builder spreads scans over its own threads and puts
// OpenCV's count back afterwards, also when it throws.
class OpenCvThreadsOff {
 public:
  OpenCvThreadsOff() : previous_(cv::getNumThreads()) { cv::setNumThreads(0); }
  ~OpenCvThreadsOff() { cv::setNumThreads(previous_); }
  OpenCvThreadsOff(const OpenCvThreadsOff&) = delete;
  OpenCvThreadsOff& operator=(const OpenCvThreadsOff&) = delete;

 private:
  int previous_;
};

CameraOpinion opinion_of(const vision::ClusterVision& v, const laser::PlattParams& platt) {
  CameraOpinion o;
  o.visibility = v.visibility;
  if (v.seen() && v.p_camera) {
    o.p_camera = v.p_camera;
    o.svm_score = score_from_probability(platt, *v.p_camera);
  }
  return o;
}

void validate(const FusionRun& run, const FusionSetup& setup) {
  if (run.scans == 0 || run.stride == 0)
    throw std::invalid_argument(fmt::format("fusion run {}: scans and stride must be > 0", run.scene));
  if (!is_scene_name(run.scene))
    throw std::invalid_argument(fmt::format("fusion run: unknown scene '{}'", run.scene));
  if (!setup.laser_model) throw std::invalid_argument("fusion setup: no laser model");
  if (!setup.sprites || setup.sprites->size() == 0)
    throw std::invalid_argument("fusion setup: no pedestrian sprites");
  if (setup.frame_size.width <= 0 || setup.frame_size.height <= 0)
    throw std::invalid_argument("fusion setup: the frame size must be positive");
}

// Everything one thread needs to turn a scan index into samples.
class ScanWorker {
 public:
  ScanWorker(const FusionRun& run, const FusionSetup& setup, const sim::SceneFrameRenderer& renderer,
             const vision::VisionDetector& fixed, const vision::VisionDetector& adaptive)
      : run_(run),
        renderer_(renderer),
        fixed_(fixed),
        adaptive_(adaptive),
        platt_(setup.svm.platt),
        simulator_(make_scene(run.scene, run.seed), run.seed),
        laser_(*setup.laser_model, setup.segmentation) {}

  void process(std::size_t index, std::vector<FusionSample>& out) {
    const std::int64_t t_ns =
        static_cast<std::int64_t>(index * run_.stride) * simulator_.geometry().scan_period_ns;
    const sim::SimulatedScan truth = simulator_.scan_at(t_ns);
    laser_.detect(truth.scan, detections_);
    render(truth, sim::hash_combine(run_.seed, static_cast<std::uint64_t>(t_ns)));
    out.clear();
    out.reserve(detections_.size());
    for (const laser::LaserDetection& d : detections_) {
      FusionSample s;
      s.label = sim::label_cluster(truth, d.cluster.indices).is_human ? 1 : -1;
      s.laser_score = d.score;
      s.p_laser = d.probability;
      s.range_m = d.cluster.range_m;
      s.scan = static_cast<std::uint32_t>(index);
      s.fixed = opinion_of(fixed_.classify(frame_, d.cluster, workspace_), platt_);
      s.adaptive = opinion_of(adaptive_.classify(frame_, d.cluster, workspace_), platt_);
      out.push_back(std::move(s));
    }
  }

 private:
  // SceneFrameRenderer::render on the run's background rather than always the first.
  void render(const sim::SimulatedScan& truth, std::uint64_t seed) {
    vision::synthesis::FrameConditions conditions;
    conditions.pitch_rad = truth.robot.attitude.pitch_rad;
    conditions.seed = seed;
    renderer_.synthesizer().render(sim::synthetic_people(truth), run_.background, conditions, frame_);
  }

  const FusionRun& run_;
  const sim::SceneFrameRenderer& renderer_;
  const vision::VisionDetector& fixed_;
  const vision::VisionDetector& adaptive_;
  laser::PlattParams platt_;
  sim::SceneSimulator simulator_;
  laser::LaserDetector laser_;
  std::vector<laser::LaserDetection> detections_;
  vision::RoiWorkspace workspace_;
  cv::Mat frame_;
};

vision::VisionOptions with_method(vision::VisionOptions options, config::RoiMethod method) {
  options.method = method;
  return options;
}

}  // namespace

std::string FusionRun::describe() const {
  return fmt::format("{} seed {} ({} scans, stride {}, background {})", scene, seed, scans, stride,
                     background);
}

double score_from_probability(const laser::PlattParams& platt, double probability) {
  if (platt.a == 0.0 || !std::isfinite(platt.a) || !std::isfinite(platt.b))
    throw std::invalid_argument("score_from_probability: Platt A must be finite and non-zero");
  if (!(probability >= 0.0 && probability <= 1.0))
    throw std::invalid_argument(fmt::format("score_from_probability: {} is not a probability", probability));
  // p = 1 / (1 + exp(A s + B))  =>  A s + B = log((1 - p) / p), bounded where double saturates.
  constexpr double kSaturation = 37.0;  // 1 / (1 + exp(-37)) rounds to 1
  double logit = 0.0;
  if (probability <= 0.0) {
    logit = 745.0;  // exp(-745) is the smallest double above 0
  } else if (probability >= 1.0) {
    logit = -kSaturation;
  } else {
    logit = std::log1p(-probability) - std::log(probability);
  }
  return (logit - platt.b) / platt.a;
}

double fixed_method_range_m(const FusionSetup& setup) {
  const double eq1_range =
      setup.vision.fixed_window.height_m * setup.calibration.fy / vision::hog_window_size.height;
  return setup.paper_fixed_range ? std::min(eq1_range, setup.vision.limits.max_range_m)
                                 : setup.vision.limits.max_range_m;
}

FusionDataset build_fusion_dataset(const FusionRun& run, const FusionSetup& setup,
                                   const ProgressFn& progress) {
  validate(run, setup);
  const vision::CameraModel camera(setup.calibration, setup.frame_size);
  vision::VisionOptions fixed_options = with_method(setup.vision, config::RoiMethod::fixed);
  fixed_options.limits.max_range_m = fixed_method_range_m(setup);
  const vision::VisionDetector fixed(camera, setup.svm, fixed_options);
  const vision::VisionDetector adaptive(camera, setup.svm,
                                        with_method(setup.vision, config::RoiMethod::adaptive));
  const sim::SceneFrameRenderer renderer(setup.calibration, setup.frame_size.width, setup.frame_size.height,
                                         setup.sprites);

  const std::size_t hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads =
      std::clamp<std::size_t>(setup.threads == 0 ? hardware : setup.threads, 1, run.scans);
  const OpenCvThreadsOff opencv_threads_off;

  std::vector<std::vector<FusionSample>> per_scan(run.scans);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards error, done and the progress callback
  std::exception_ptr error;
  std::size_t done = 0;
  std::size_t clusters = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::size_t report_every = std::max<std::size_t>(1, run.scans / 10);

  const auto work = [&] {
    try {
      ScanWorker worker(run, setup, renderer, fixed, adaptive);
      for (std::size_t i = next++; i < run.scans && !failed; i = next++) {
        worker.process(i, per_scan[i]);
        const std::lock_guard lock(mutex);
        ++done;
        clusters += per_scan[i].size();
        if (progress && (done % report_every == 0 || done == run.scans)) {
          const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          progress(fmt::format("fusion {}: {}/{} scans, {} clusters, {:.0f} s", run.scene, done, run.scans,
                               clusters, seconds));
        }
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::jthread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  pool.clear();  // joins
  if (error) std::rethrow_exception(error);

  FusionDataset out;
  out.run = run;
  out.scans = run.scans;
  out.samples.reserve(clusters);
  for (auto& scan : per_scan) out.samples.insert(out.samples.end(), scan.begin(), scan.end());
  return out;
}

}  // namespace ugvwatch::evaluation
