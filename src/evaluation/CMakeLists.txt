# Evaluation: labelled data sets (simulated and recorded), metrics, DET curves, plots and tables for
# the laser classifier and for its fusion with the camera; the train-laser and eval subcommands are
# thin wrappers around it.
find_package(ZLIB REQUIRED)

ugvwatch_add_module(ugvwatch_evaluation
  SOURCES
    laser_dataset.cpp
    cutout_dataset.cpp
    json_lines.cpp
    real_scans.cpp
    static_clutter.cpp
    site_negatives.cpp
    real_corpus.cpp
    real_folds.cpp
    real_folds_report.cpp
    held_out_comparison.cpp
    labels.cpp
    metrics.cpp
    table.cpp
    plot.cpp
    laser_evaluation.cpp
    real_evaluation.cpp
    laser_training.cpp
    report.cpp
    laser_report.cpp
    training_scenes.cpp
    fusion_dataset.cpp
    fusion_evaluation.cpp
    fusion_report.cpp
  PUBLIC_LIBS ugvwatch_laser ugvwatch_sim_scene ugvwatch_config ugvwatch_vision ugvwatch_sim_camera
    ugvwatch_fusion
  PRIVATE_LIBS fmt::fmt ZLIB::ZLIB nlohmann_json::nlohmann_json ${OpenCV_LIBS})
