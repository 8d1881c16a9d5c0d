# What is run on the simulated world and what it measures: the closed loop (`simulate`) and its summary, the
# fault campaign's episodes and report, a trajectory file evaluated against a synthetic recording's truth.
sonopath_module(experiment
  src/campaign_episode.cpp
  src/campaign_report.cpp
  src/closed_loop.cpp
  src/closed_loop_report.cpp
  src/trajectory_evaluation.cpp
)
target_link_libraries(sonopath_experiment
  PUBLIC sonopath::sim sonopath::system sonopath::perception_io sonopath::control nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads)
