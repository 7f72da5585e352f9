#include "soak_monitor.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "triprtd/experiment/experiment.h"

namespace triprtd::services {

long ResidentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

Result<SoakMonitor> SoakMonitor::FromLaunchStatus(const std::filesystem::path& status_file) {
  std::ifstream in(status_file);
  if (!in) return Fail(status_file.string() + ": cannot read the launcher's status file");
  const nlohmann::json status = nlohmann::json::parse(in, nullptr, false);
  if (status.is_discarded() || !status.contains("processes") || !status["processes"].is_array()) {
    return Fail(status_file.string() + ": not a launcher status file (no processes list)");
  }
  SoakMonitor m = SelfOnly();
  for (const auto& p : status["processes"]) {
    const int pid = p.value("pid", 0);
    if (pid <= 0 || pid == getpid() || p.value("state", "") != "running") continue;
    m.watched_.push_back({p.value("instance", "pid " + std::to_string(pid)), pid, 0, {}});
  }
  return m;
}

SoakMonitor SoakMonitor::SelfOnly() {
  SoakMonitor m;
  m.watched_.push_back({"latency_bench (this process)", getpid(), 0, {}});
  return m;
}

void SoakMonitor::SampleStart() {
  for (Watched& w : watched_) w.start_kb = ResidentKb(w.pid);
}

void SoakMonitor::Sample() {
  for (Watched& w : watched_) w.rss_kb.push_back(ResidentKb(w.pid));
}

nlohmann::json SoakMonitor::Json(const std::vector<double>& e2e_us, int window) const {
  nlohmann::json windows = nlohmann::json::array();
  for (std::size_t at = 0; at < e2e_us.size(); at += static_cast<std::size_t>(window)) {
    const auto end = std::min(e2e_us.size(), at + static_cast<std::size_t>(window));
    const experiment::Stats s =
        experiment::StatsOf(std::vector<double>(e2e_us.begin() + static_cast<std::ptrdiff_t>(at),
                                                e2e_us.begin() + static_cast<std::ptrdiff_t>(end)));
    windows.push_back(
        {{"count", s.count}, {"median_us", s.median}, {"p99_us", s.p99}, {"max_us", s.max}});
  }
  nlohmann::json j = {{"window", window}, {"windows", windows}};
  if (!windows.empty()) {
    const double first = windows.front()["p99_us"], last = windows.back()["p99_us"];
    j["p99_first_us"] = first;
    j["p99_last_us"] = last;
    j["p99_last_over_first"] = first > 0 ? last / first : 0.0;
  }
  nlohmann::json rss = nlohmann::json::object(), growth = nlohmann::json::object(),
                 start = nlohmann::json::object();
  nlohmann::json gone = nlohmann::json::array();
  double worst = 0;
  std::string worst_instance;
  for (const Watched& w : watched_) {
    rss[w.instance] = w.rss_kb;
    start[w.instance] = w.start_kb;
    if (w.rss_kb.size() >= 2 && w.rss_kb.front() > 0 && w.rss_kb.back() <= 0)
      gone.push_back(w.instance);
    if (w.rss_kb.size() < 2 || w.rss_kb.front() <= 0 || w.rss_kb.back() <= 0) continue;
    const double pct = 100.0 * static_cast<double>(w.rss_kb.back() - w.rss_kb.front()) /
                       static_cast<double>(w.rss_kb.front());
    growth[w.instance] = pct;
    if (worst_instance.empty() || pct > worst) worst = pct, worst_instance = w.instance;
  }
  j["rss_kb"] = rss;
  j["rss_growth_pct"] = growth;
  j["rss_growth_max_pct"] = worst;
  j["rss_growth_max_instance"] = worst_instance;
  j["rss_start_kb"] = start;
  j["gone"] = gone;
  j["processes_watched"] = watched_.size();
  return j;
}

std::string SoakMonitor::Markdown(const nlohmann::json& soak) {
  std::ostringstream md;
  char line[256];
  md << "\n## Soak\n\nEnd to end per window of " << soak["window"].get<int>()
     << " requests, and the resident memory of every process of the deployment at each window's "
        "end.\n\n"
        "| requests | median [µs] | p99 [µs] | max [µs] |\n|---|---|---|---|\n";
  int from = 0;
  for (const auto& w : soak["windows"]) {
    const int n = w["count"].get<int>();
    std::snprintf(line, sizeof line, "| %d–%d | %.0f | %.0f | %.0f |\n", from + 1, from + n,
                  w["median_us"].get<double>(), w["p99_us"].get<double>(),
                  w["max_us"].get<double>());
    md << line;
    from += n;
  }
  if (soak.contains("p99_last_over_first")) {
    std::snprintf(line, sizeof line, "\np99 of the last window / the first: %.2f.\n",
                  soak["p99_last_over_first"].get<double>());
    md << line;
  }
  md << "\n| process | RSS before the first round [kB] | after the first window [kB] | at the end "
        "[kB] | growth "
        "[%] |\n|---|---|---|---|---|\n";
  const nlohmann::json no_start = nlohmann::json::object();
  const nlohmann::json& start = soak.contains("rss_start_kb") ? soak["rss_start_kb"] : no_start;
  for (const auto& [instance, samples] : soak["rss_kb"].items()) {
    if (samples.size() < 2) continue;
    const double pct = soak["rss_growth_pct"].value(instance, 0.0);
    std::snprintf(line, sizeof line, "| %s | %ld | %ld | %ld | %+.2f |\n", instance.c_str(),
                  start.value(instance, 0L), samples.front().get<long>(),
                  samples.back().get<long>(), pct);
    md << line;
  }
  std::snprintf(line, sizeof line, "\nLargest growth: %+.2f %% (%s), over %zu processes.\n",
                soak["rss_growth_max_pct"].get<double>(),
                soak["rss_growth_max_instance"].get<std::string>().c_str(),
                soak["processes_watched"].get<std::size_t>());
  md << line;
  if (soak.contains("gone") && !soak["gone"].empty())
    md << "Gone before the end: " << soak["gone"].dump() << ".\n";
  return md.str();
}

}  // namespace triprtd::services
