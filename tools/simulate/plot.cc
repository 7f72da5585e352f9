#include "plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace triprtd::simulate {
namespace {

using biped::Point;

// Margins around the drawn figures, and the ground strip shown below y = 0 [m].
constexpr double kMarginX = 0.15;
constexpr double kMarginTop = 0.1;
constexpr double kGroundDepth = 0.08;

// Colour indices of frames.dat column 3 (tools/plot/common.gp gives their colours).
constexpr int kProsthesisColour = 1;
constexpr int kIntactColour = 2;
constexpr int kTorsoColour = 3;

// A gnuplot single-quoted string literal: '' stands for one quote inside.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

std::string Num(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

struct Bounds {
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();
  void Add(double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymax = std::max(ymax, y);
  }
};

// Variables that set the plot range and a picture size with equal axis scales, `height` px
// tall (the width follows the aspect ratio, bounded to [min_width, max_width]).
std::string RangeVariables(const Bounds& b, int height, int min_width, int max_width) {
  const double xmin = b.xmin - kMarginX;
  const double xmax = b.xmax + kMarginX;
  const double ymin = -kGroundDepth;
  const double ymax = b.ymax + kMarginTop;
  // The extra pixels leave room for the axis labels and the key.
  const int width =
      std::clamp(static_cast<int>(std::lround(height * (xmax - xmin) / (ymax - ymin))) + 150,
                 min_width, max_width);
  return "xmin=" + Num(xmin) + "; xmax=" + Num(xmax) + "; ymin=" + Num(ymin) +
         "; ymax=" + Num(ymax) + "; width=" + std::to_string(width) +
         "; height=" + std::to_string(height);
}

// Runs `program -e variables script` without a shell, appending its output to `log`.
Result<void> RunGnuplot(const std::string& program, const std::string& variables,
                        const std::filesystem::path& script, const std::filesystem::path& log) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    return Fail(script.string() + ": plot script not found (see --plot-dir)");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const std::string script_name = script.string();
  std::vector<std::string> args = {program, "-e", variables, script_name};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error =
      posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    return Fail("cannot run " + program + ": " + std::strerror(spawn_error));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return Fail("waiting for " + program + ": " + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status)
                                ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
    // 127 from a spawned child means the program could not be executed.
    return Fail(program + " " + how + " on " + script.filename().string() + " (see " +
                log.string() + ")");
  }
  return {};
}

}  // namespace

Result<void> RunGnuplotScript(const std::string& program, const std::string& variables,
                              const std::filesystem::path& script,
                              const std::filesystem::path& log) {
  return RunGnuplot(program, variables, script, log);
}

std::string GnuplotQuote(const std::string& text) { return Quote(text); }

std::vector<int> SelectFrames(const std::vector<biped::Sample>& samples, double interval) {
  std::vector<int> frames;
  if (samples.empty()) return frames;
  // A small slack so that a sample grid of exactly `interval`/k is not skipped by rounding.
  const double slack = 1e-9;
  double next = samples.front().t;
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    if (samples[i].t + slack >= next) {
      frames.push_back(i);
      next = samples[i].t + interval;
    }
  }
  if (frames.back() != static_cast<int>(samples.size()) - 1) {
    frames.push_back(static_cast<int>(samples.size()) - 1);
  }
  return frames;
}

Result<void> WriteFrames(const std::filesystem::path& file, const biped::BipedModel& model,
                         const std::vector<biped::Sample>& samples,
                         const std::vector<int>& frames) {
  std::ofstream out(file);
  if (!out) return Fail(file.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
  out.precision(8);
  out << "# Stick-figure frames, one gnuplot index block each: x [m], y [m], colour index "
         "(1 prosthesis leg, 2 intact leg, 3 torso), t [s]\n";
  for (int f : frames) {
    const biped::Sample& s = samples[f];
    const bool pis = s.x.prosthesis_in_stance;
    const auto p = model.AllPositions(s.x.q, pis);
    auto row = [&](Point point, int colour) {
      const biped::Vec2& r = p[static_cast<int>(point)];
      out << s.stance_foot_x + r.x() << ' ' << r.y() << ' ' << colour << ' ' << s.t << '\n';
    };
    const int stance = pis ? kProsthesisColour : kIntactColour;
    const int swing = pis ? kIntactColour : kProsthesisColour;
    out << "# frame t = " << s.t << " s, step " << s.step_index << '\n';
    // Polylines separated by one blank line; frames by two (gnuplot's index blocks).
    row(Point::kHip, kTorsoColour);
    row(Point::kHead, kTorsoColour);
    out << '\n';
    row(Point::kHip, swing);
    row(Point::kSwingKnee, swing);
    row(Point::kSwingFoot, swing);
    out << '\n';
    row(Point::kHip, stance);
    row(Point::kStanceKnee, stance);
    row(Point::kStanceFoot, stance);
    out << "\n\n";
  }
  out.close();
  if (!out) return Fail(file.string() + ": write failed");
  return {};
}

PlotReport MakePlots(const biped::BipedModel& model, const biped::SimulationResult& result,
                     const std::filesystem::path& out_dir, const PlotOptions& options) {
  PlotReport report;
  const std::vector<int> frames = SelectFrames(result.samples, options.strobe_interval);
  if (frames.empty()) {
    report.failures.push_back({"frames.dat", "no samples to plot"});
    return report;
  }
  const std::filesystem::path frames_file = out_dir / "frames.dat";
  if (Result<void> written = WriteFrames(frames_file, model, result.samples, frames); !written) {
    report.failures.push_back({frames_file.filename().string(), written.error().message});
    return report;
  }
  report.written.push_back(frames_file);

  Bounds bounds;
  for (int f : frames) {
    const biped::Sample& s = result.samples[f];
    for (const biped::Vec2& r : model.AllPositions(s.x.q, s.x.prosthesis_in_stance)) {
      bounds.Add(s.stance_foot_x + r.x(), r.y());
    }
  }
  std::string impacts;
  for (const biped::Event& event : result.events) {
    if (event.kind == biped::EventKind::kHeelStrike) impacts += Num(event.time) + " ";
  }

  const std::filesystem::path log = out_dir / "gnuplot.log";
  std::error_code ec;
  std::filesystem::remove(log, ec);
  std::string dir = options.plot_dir.string();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  const std::string common = "dir=" + Quote(dir) + "; datafile=" + Quote(frames_file.string());
  auto draw = [&](const std::string& script, const std::filesystem::path& output,
                  const std::string& variables) {
    const std::string all = variables + "; outfile=" + Quote(output.string());
    if (Result<void> ran = RunGnuplot(options.gnuplot, all, options.plot_dir / script, log); ran) {
      report.written.push_back(output);
    } else {
      report.failures.push_back({output.filename().string(), ran.error().message});
    }
  };

  // A trip obstacle is drawn where it stood in the world, as the thin board the model has.
  std::string obstacle;
  const biped::ObstacleRecord& face = result.obstacle;
  if (face.placed) {
    double foot_x = 0.0;
    for (const biped::Sample& s : result.samples) {
      if (s.step_index == face.step_index) {
        foot_x = s.stance_foot_x;
        break;
      }
    }
    obstacle = "; face_x=" + Num(foot_x + face.face.x) + "; face_top=" + Num(face.face.top);
  }
  const std::string strobe_range = RangeVariables(bounds, 600, 500, 4000);
  draw("stick_figure.gp", out_dir / "stick_figure.png",
       common + "; format='png'; " + strobe_range + obstacle);
  draw("stick_figure.gp", out_dir / "stick_figure.svg",
       common + "; format='svg'; " + strobe_range + obstacle);
  const int delay_cs = std::max(1, static_cast<int>(std::lround(options.strobe_interval * 100.0)));
  draw("stick_animation.gp", out_dir / "stick_figure.gif",
       common + "; nframes=" + std::to_string(frames.size()) + "; delay=" +
           std::to_string(delay_cs) + "; " + RangeVariables(bounds, 360, 400, 1600) + obstacle);
  if (face.placed) {
    std::string marks;
    for (const biped::Event& event : result.events) {
      if (event.kind == biped::EventKind::kPhaseSwitch ||
          event.kind == biped::EventKind::kHeelStrike) {
        marks += Num(event.time) + " ";
      }
    }
    draw("trip.gp", out_dir / "trip.png",
         "dir=" + Quote(dir) + "; datafile=" + Quote((out_dir / "trajectory.csv").string()) +
             "; marks=" + Quote(marks) + "; t_end=" +
             Num(result.steps.empty() ? result.final_time : result.steps.front().end_time + 0.1));
  }
  draw("joint_angles.gp", out_dir / "joint_angles.png",
       "dir=" + Quote(dir) + "; datafile=" + Quote((out_dir / "trajectory.csv").string()) +
           "; impacts=" + Quote(impacts));
  return report;
}

}  // namespace triprtd::simulate
