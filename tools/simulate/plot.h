#pragma once
/// Pictures of a simulated walk. The C++ side only writes data files; gnuplot draws them with
/// the scripts in tools/plot/ (stick_figure.gp, stick_animation.gp, joint_angles.gp).

#include <filesystem>
#include <string>
#include <vector>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"

namespace triprtd::simulate {

struct PlotOptions {
  std::filesystem::path plot_dir;   ///< folder holding the *.gp scripts
  double strobe_interval = 0.04;    ///< time between stick-figure frames [s]
  std::string gnuplot = "gnuplot";  ///< program, looked up on PATH
};

/// A picture that could not be drawn, and why.
struct PlotFailure {
  std::string file;     ///< output file name
  std::string message;  ///< e.g. "cannot run gnuplot: No such file or directory"
};

/// What MakePlots produced; a failed picture is an entry in `failures`, not an error.
struct PlotReport {
  std::vector<std::filesystem::path> written;
  std::vector<PlotFailure> failures;
};

/// Indices of the samples drawn as stick-figure frames: the first, then one at least
/// `interval` [s] after the previous, and always the last.
std::vector<int> SelectFrames(const std::vector<biped::Sample>& samples, double interval);

/// Writes frames.dat (one gnuplot index block per frame: x [m], y [m], colour index 1
/// prosthesis leg / 2 intact leg / 3 torso, t [s]), in world coordinates.
Result<void> WriteFrames(const std::filesystem::path& file, const biped::BipedModel& model,
                         const std::vector<biped::Sample>& samples, const std::vector<int>& frames);

/// Writes frames.dat into `out_dir` and runs gnuplot for stick_figure.{png,svg},
/// stick_figure.gif and joint_angles.png (the last reads `out_dir`/trajectory.csv).
/// gnuplot's own messages go to `out_dir`/gnuplot.log.
PlotReport MakePlots(const biped::BipedModel& model, const biped::SimulationResult& result,
                     const std::filesystem::path& out_dir, const PlotOptions& options);

/// Runs `program -e variables script` without a shell, appending its output to `log`.
Result<void> RunGnuplotScript(const std::string& program, const std::string& variables,
                              const std::filesystem::path& script,
                              const std::filesystem::path& log);
/// A gnuplot single-quoted string literal for `text`.
std::string GnuplotQuote(const std::string& text);

}  // namespace triprtd::simulate
