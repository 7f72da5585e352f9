// triprtd_recorder: records DDS topics into MCAP (README.md). Raw payloads, verbatim.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "recorder_service.h"
#include "service_support.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/common/file_io.h"

namespace {

using namespace triprtd;

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

// The "triprtd" Metadata record: what produced the recording.
std::map<std::string, std::string> RecordingMetadata(const services::ServiceOptions& options,
                                                     const std::vector<std::string>& patterns) {
  std::map<std::string, std::string> m;
  m["software_version"] = std::string(TRIPRTD_VERSION) + " (git " + TRIPRTD_GIT_COMMIT + ")";
  auto config_hash = bundle::Sha256OfFile(options.config);
  m["config_file"] = options.config;
  m["config_hash"] = config_hash ? *config_hash : "none (" + config_hash.error().message + ")";
  const std::filesystem::path manifest =
      std::filesystem::path(options.bundle) / bundle::kManifestName;
  auto bundle_id = bundle::Sha256OfFile(manifest);
  m["bundle_dir"] = options.bundle;
  m["bundle_id"] = bundle_id ? *bundle_id : "none (" + bundle_id.error().message + ")";
  if (auto read = bundle::ReadManifest(options.bundle)) m["bundle_config_hash"] = read->config_hash;
  m["dds_domain"] = std::to_string(options.domain);
  m["dds_profile"] = options.profile;
  std::string topics;
  for (const std::string& p : patterns) topics += (topics.empty() ? "" : " ") + p;
  m["topics"] = topics;
  m["started_utc"] = UtcNow();
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  m["host"] = host;
  return m;
}

struct RecorderOptions {
  services::ServiceOptions service;
  std::string out;
  std::vector<std::string> patterns{".*"};
  std::uint64_t split_bytes = 0;
  double split_seconds = 0, duration_s = 0;
  std::uint64_t chunk_bytes = 1u << 20;
  int zstd_level = 3, batch_ms = 5;
  bool no_compression = false, overwrite = false;
  std::string stats_file, await_writers;
};

void AddOptions(CLI::App& app, RecorderOptions* o) {
  services::AddServiceOptions(app, &o->service, /*bundle_options=*/true);
  app.add_option("--out", o->out, "MCAP file to write (written as FILE.part, renamed on close)")
      ->required();
  app.add_option("--topics", o->patterns, "topic names or regexes (full match), any number")
      ->capture_default_str();
  app.add_option("--split-bytes", o->split_bytes,
                 "start a new file (FILE_000.mcap, ...) past this many bytes; 0: never")
      ->capture_default_str();
  app.add_option("--split-seconds", o->split_seconds,
                 "start a new file past this much recorded time [s]; 0: never")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o->duration_s, "stop after this long [s]; 0: at SIGINT/SIGTERM")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--chunk-bytes", o->chunk_bytes, "uncompressed bytes per MCAP chunk")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1024}, std::uint64_t{1} << 30));
  app.add_option("--zstd-level", o->zstd_level, "zstd compression level of the chunks")
      ->capture_default_str()
      ->check(CLI::Range(1, 19));
  app.add_flag("--no-compression", o->no_compression, "write uncompressed chunks");
  app.add_option("--batch-ms", o->batch_ms, "take what the readers hold every this many ms")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--await-writers", o->await_writers,
                 "Say HEALTH_OK only once these topics have writers: TOPIC[*count],... (e.g. "
                 "StumbleEvent,PlanResult*10; "
                 "a driver that waits for the recorder's Health then loses no first sample; "
                 "default: OK at once)");
  app.add_flag("--overwrite", o->overwrite,
               "replace an existing recording of that name (else refuse to start)");
  app.add_option("--stats-file", o->stats_file,
                 "write per-topic counts, files and CPU time here (JSON) on exit");
}

services::RecordingOptions RecordingOptionsOf(const RecorderOptions& o) {
  services::RecordingOptions r;
  r.out = o.out;
  r.split_bytes = o.split_bytes;
  r.split_seconds = o.split_seconds;
  r.mcap.chunk_size = o.chunk_bytes;
  r.mcap.compress = !o.no_compression;
  r.mcap.zstd_level = o.zstd_level;
  r.metadata = RecordingMetadata(o.service, o.patterns);
  return r;
}

// Records until stopped (or --duration), then logs and writes the statistics.
Result<void> Record(services::RecorderService& service, services::ServiceRuntime& rt,
                    const RecorderOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();
  Result<void> ran = service.Run(*rt.stop, std::chrono::duration<double>(o.duration_s),
                                 std::chrono::milliseconds(o.batch_ms));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu_s = CpuSeconds() - cpu_start;
  const services::Recording& rec = service.recording();
  std::uint64_t total = 0;
  nlohmann::json counts = nlohmann::json::object();
  nlohmann::json per_topic = nlohmann::json::object();
  for (const auto& [topic, t] : rec.totals()) {
    counts[topic] = t.messages;
    per_topic[topic] = {{"messages", t.messages},
                        {"bytes", t.bytes},
                        {"first_ns", t.first_log_time_ns},
                        {"last_ns", t.last_log_time_ns}};
    total += t.messages;
  }
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : rec.files()) files.push_back(f.string());
  spdlog::info(
      "recorder: stopping: {} of {} received samples recorded ({:.1f} MB payload) in {} file(s), "
      "{:.2f} s CPU in "
      "{:.1f} s",
      total, service.received(), static_cast<double>(rec.bytes()) / 1e6, rec.files().size(), cpu_s,
      wall_s);
  if (!o.stats_file.empty()) {
    nlohmann::json stats{{"counts", counts},
                         {"recorded", total},
                         {"received", service.received()},
                         {"payload_bytes", rec.bytes()},
                         {"files", files},
                         {"cpu_s", cpu_s},
                         {"wall_s", wall_s},
                         {"ok", ran.has_value()},
                         {"log_span_s", rec.log_span_s()},
                         {"topics", per_topic}};
    // The tests and the report read it: a file that could not be written fails the run.
    Result<void> wrote = WriteFileAtomically(o.stats_file, stats.dump(2) + "\n");
    if (ran && !wrote) return wrote;
  }
  return ran;
}

int Run(int argc, char** argv) {
  const std::string name = "recorder";
  CLI::App app{
      "TRIP-RTD recorder: records DDS topics (serialized payloads, verbatim) into MCAP files"};
  RecorderOptions o;
  AddOptions(app, &o);
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, name)) return *rc;

  const std::filesystem::path first_file = o.split_bytes > 0 || o.split_seconds > 0
                                               ? services::SplitFileName(o.out, 0)
                                               : std::filesystem::path(o.out);
  if (!o.overwrite && std::filesystem::exists(first_file)) {
    return services::Refuse(name,
                            "--out: " + first_file.string() + " exists (--overwrite replaces it)");
  }
  auto topics = services::SelectTopics(o.patterns);
  if (!topics) return services::Refuse(name, topics.error().message);
  std::vector<services::AwaitedWriters> await;
  if (!o.await_writers.empty()) {
    auto parsed = services::ParseAwaitedWriters(o.await_writers, *topics);
    if (!parsed) return services::Refuse(name, "--await-writers: " + parsed.error().message);
    await = std::move(*parsed);
  }
  try {
    Result<services::ServiceRuntime> rt = services::StartService(o.service, name);
    if (!rt) return services::Refuse(name, rt.error().message);
    auto recording = services::Recording::Open(RecordingOptionsOf(o));
    if (!recording) return services::Refuse(name, recording.error().message);
    // The raw readers on a participant of their own: the Health publisher's typed Health
    // endpoint and a raw Health reader cannot share one (one TopicDataType per type name).
    auto raw = rt->factory->Create(o.service.profile, o.service.domain);
    if (!raw) return services::Refuse(name, raw.error().message);
    auto service = services::RecorderService::Create(*raw, *topics, std::move(*recording),
                                                     rt->health.get(), std::move(await));
    if (!service) return services::Refuse(name, service.error().message);
    std::string names;
    for (const auto* t : *topics) names.append(" ").append(t->topic);
    spdlog::info("recorder: serving: domain {}, profile {}, recording{} into {}", o.service.domain,
                 o.service.profile, names, o.out);
    if (Result<void> ran = Record(**service, *rt, o); !ran) {
      spdlog::critical("recorder: {}", ran.error().message);
      return 1;
    }
  } catch (const std::exception& error) {
    spdlog::critical("recorder: {}", error.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return triprtd::services::Guarded("triprtd_recorder", [&] { return Run(argc, argv); });
}
