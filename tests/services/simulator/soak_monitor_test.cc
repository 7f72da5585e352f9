// The soak's monitor (issue 9) must see memory growth when there is some, and name a process
// that died: otherwise the soak's "+0.00 %" would prove nothing.
#include "soak_monitor.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/biped_fixtures.h"
#include "triprtd/experiment/experiment.h"

namespace triprtd::services {
namespace {

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "." + std::to_string(getpid()) + ".json");
}

TEST(SoakMonitorTest, SeesTheGrowthOfMemoryThatIsTouched) {
  SoakMonitor m = SoakMonitor::SelfOnly();
  m.SampleStart();
  m.Sample();
  constexpr std::size_t kBytes = 128u << 20;
  std::vector<char> block(kBytes);
  // Touch every page so that it is resident (volatile: the stores cannot be optimised away).
  volatile char* pages = block.data();
  for (std::size_t i = 0; i < kBytes; i += 4096) pages[i] = static_cast<char>(i);
  m.Sample();
  const nlohmann::json j = m.Json({}, 1000);
  const std::vector<long> kb = j["rss_kb"]["latency_bench (this process)"].get<std::vector<long>>();
  ASSERT_EQ(kb.size(), 2u);
  const long grown_kb = kb[1] - kb[0];
  triprtd::testing::ReportMeasured("rss_growth_over_touched",
                                   static_cast<double>(grown_kb) / (kBytes / 1024.0));
  EXPECT_GE(grown_kb, static_cast<long>(0.95 * kBytes / 1024))
      << "the touched block must show in VmRSS";
  // Under AddressSanitizer every 8 bytes touched also make 1 byte of shadow resident (measured
  // 147 488 kB for the 131 072 kB block, 1.125x); without it, 1.00003x.
  EXPECT_LE(grown_kb, static_cast<long>(1.20 * kBytes / 1024));
  EXPECT_GT(j["rss_growth_max_pct"].get<double>(), 5.0);
  EXPECT_EQ(j["rss_growth_max_instance"], "latency_bench (this process)");
  EXPECT_GT(j["rss_start_kb"]["latency_bench (this process)"].get<long>(), 0);
  EXPECT_TRUE(j["gone"].empty());
}

TEST(SoakMonitorTest, AProcessThatDiesIsNamedAndNotCompared) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    for (;;) pause();
  }
  const std::filesystem::path status = TempFile("soak_status");
  {
    std::ofstream out(status);
    out << nlohmann::json{{"processes",
                           {{{"instance", "worker_x"}, {"pid", child}, {"state", "running"}},
                            {{"instance", "done_y"}, {"pid", child}, {"state", "exited"}}}}}
               .dump();
  }
  auto m = SoakMonitor::FromLaunchStatus(status);
  std::filesystem::remove(status);
  ASSERT_TRUE(m) << m.error().message;
  m->Sample();
  EXPECT_GT(ResidentKb(child), 0);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_EQ(ResidentKb(child), 0);
  m->Sample();
  const nlohmann::json j = m->Json({}, 1000);
  EXPECT_EQ(j["processes_watched"], 2u)
      << "this process and the running child; an exited one is not watched";
  ASSERT_EQ(j["gone"].size(), 1u);
  EXPECT_EQ(j["gone"][0], "worker_x");
  EXPECT_FALSE(j["rss_growth_pct"].contains("worker_x"))
      << "a gone process has no growth to compare";
  EXPECT_NE(SoakMonitor::Markdown(j).find("Gone before the end: [\"worker_x\"]"),
            std::string::npos);
}

TEST(SoakMonitorTest, WindowsAndTheDriftRatioFollowTheSamples) {
  // 2500 rounds in windows of 1000: the last window is the short one, and its p99 is ten times
  // the first's.
  std::vector<double> e2e(2500);
  for (std::size_t i = 0; i < e2e.size(); ++i)
    e2e[i] = (i < 2000 ? 1000.0 : 10000.0) + static_cast<double>(i % 100);
  const nlohmann::json j = SoakMonitor::SelfOnly().Json(e2e, 1000);
  ASSERT_EQ(j["windows"].size(), 3u);
  EXPECT_EQ(j["windows"][0]["count"], 1000);
  EXPECT_EQ(j["windows"][2]["count"], 500);
  const experiment::Stats first =
      experiment::StatsOf(std::vector<double>(e2e.begin(), e2e.begin() + 1000));
  const experiment::Stats last =
      experiment::StatsOf(std::vector<double>(e2e.begin() + 2000, e2e.end()));
  EXPECT_DOUBLE_EQ(j["p99_first_us"].get<double>(), first.p99);
  EXPECT_DOUBLE_EQ(j["p99_last_us"].get<double>(), last.p99);
  EXPECT_NEAR(j["p99_last_over_first"].get<double>(), last.p99 / first.p99, 1e-12);
  EXPECT_GT(j["p99_last_over_first"].get<double>(), 9.0);
}

TEST(SoakMonitorTest, RefusesAMissingOrForeignStatusFileNamingIt) {
  const std::filesystem::path missing = TempFile("no_such_status");
  auto a = SoakMonitor::FromLaunchStatus(missing);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find(missing.string()), std::string::npos) << a.error().message;
  const std::filesystem::path foreign = TempFile("foreign_status");
  std::ofstream(foreign) << R"({"rounds": 3})";
  auto b = SoakMonitor::FromLaunchStatus(foreign);
  std::filesystem::remove(foreign);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("not a launcher status file"), std::string::npos)
      << b.error().message;
  EXPECT_NE(b.error().message.find(foreign.string()), std::string::npos) << b.error().message;
}

}  // namespace
}  // namespace triprtd::services
