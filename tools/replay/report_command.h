#pragma once
/// triprtd_replay's `account` and `report` subcommands (README.md): they read the files of a
/// recorded deployment run (recording, DDS report, recorder and launcher statistics) and hand
/// them to record_report.h; the launching stays in tools/replay/record_replay_report.sh.

#include <memory>
#include <optional>

#include <CLI/CLI.hpp>

namespace triprtd::replay {

class ReportCommands {
 public:
  /// Adds both subcommands to `app`.
  explicit ReportCommands(CLI::App& app);
  ~ReportCommands();
  ReportCommands(const ReportCommands&) = delete;
  ReportCommands& operator=(const ReportCommands&) = delete;

  /// After parsing: the exit status of the one of them that was given, or nullopt.
  std::optional<int> RunParsed() const;

 private:
  struct Options;
  std::unique_ptr<Options> o_;
};

}  // namespace triprtd::replay
