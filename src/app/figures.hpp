#pragma once
// The report's figures, drawn by gnuplot (SVG): each figure is a data file and a gnuplot
// script kept next to it (so a figure can be restyled and redrawn by hand), and the SVG.

#include <filesystem>
#include <string>
#include <vector>

#include "sim/model.hpp"
#include "sim/vec2.hpp"
#include "tasks/evaluation.hpp"
#include "tasks/value_map.hpp"

namespace sslrl::app {

// Thrown when gnuplot is missing or fails; the message says which figure and why.
class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "gnuplot 5.4 patchlevel 4", or empty if gnuplot cannot be run.
std::string gnuplot_version();

struct Path2 {
  std::vector<sim::Vec2> points;
};

// One recorded episode for the trajectory figure.
struct TrajectoryRecord {
  std::string label;            // e.g. "seed 12: goal"
  Path2 agent;
  Path2 ball;
  Path2 other;                  // keeper or receiver; empty if none
};

struct LearningCurvePoint {
  double episodes = 0;
  double rate = 0, lo = 0, hi = 0;  // success rate and its 95% interval, 0..1
};

struct OutcomeBars {
  std::vector<std::string> categories;  // success first, then the failures
  std::vector<int> learned;
  std::vector<int> handcoded;
};

struct SuccessBar {
  std::string label;
  double learned = 0, learned_lo = 0, learned_hi = 0;
  double handcoded = 0, handcoded_lo = 0, handcoded_hi = 0;
  double untrained = 0;
};

// Each writes `dir/<stem>.svg` (and its .dat/.gp beside it in dir/src/) and returns the SVG path.
std::filesystem::path plot_learning_curve(const std::filesystem::path& dir, const std::string& stem,
                                          const std::string& title,
                                          const std::vector<LearningCurvePoint>& curve,
                                          double handcoded_rate);
std::filesystem::path plot_value_map(const std::filesystem::path& dir, const std::string& stem,
                                     const std::string& title, const sim::Model& model,
                                     const tasks::ValueMap& map, sim::Vec2 ball, sim::Vec2 target,
                                     sim::Vec2 agent_heading_dir, const std::vector<sim::Vec2>& others);
std::filesystem::path plot_trajectories(const std::filesystem::path& dir, const std::string& stem,
                                        const std::string& title, const sim::Model& model,
                                        const std::vector<TrajectoryRecord>& episodes);
std::filesystem::path plot_outcomes(const std::filesystem::path& dir, const std::string& stem,
                                    const std::string& title, const OutcomeBars& bars);
std::filesystem::path plot_success_rates(const std::filesystem::path& dir, const std::string& stem,
                                         const std::vector<SuccessBar>& bars);

}  // namespace sslrl::app
