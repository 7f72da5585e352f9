#include "service_support.h"

#include <cstdio>

#include <spdlog/spdlog.h>

#include "triprtd/bundle/manifest.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/gait/gait_io.h"

namespace triprtd::services {

void AddServiceOptions(CLI::App& app, ServiceOptions* o, bool bundle_options) {
  app.add_option(
      "--profiles", o->profiles,
      "Fast DDS XML profiles file (default: deploy/dds/profiles.xml or $TRIPRTD_DDS_PROFILES)");
  app.add_option("--extra-profiles", o->extra_profiles,
                 "More XML profile files, loaded after --profiles");
  app.add_option("--profile", o->profile, "Participant profile")->capture_default_str();
  app.add_option("--domain", o->domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0u, transport::kMaxDomainId));
  if (bundle_options) {
    app.add_option("--bundle", o->bundle, "Artifact bundle directory")->capture_default_str();
    app.add_option("--config", o->config, "Offline pipeline config (YAML)")->capture_default_str();
  }
  app.add_option("--instance", o->instance, "Instance name in Health (default: the service name)");
  app.add_option("--log-level", o->log_level, "Log level (debug: one line per message)")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

Result<ServiceRuntime> StartService(const ServiceOptions& options, const std::string& service) {
  ServiceRuntime rt;
  const spdlog::level::level_enum level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off") {
    return Fail("--log-level: unknown level '" + options.log_level + "'");
  }
  spdlog::set_level(level);
  Result<std::unique_ptr<transport::StopSignal>> stop = transport::StopSignal::Install();
  if (!stop) return std::unexpected(stop.error());
  rt.stop = std::move(*stop);
  std::vector<std::filesystem::path> files{options.profiles.empty()
                                               ? transport::DefaultProfilesFile()
                                               : std::filesystem::path(options.profiles)};
  for (const std::string& f : options.extra_profiles) files.emplace_back(f);
  Result<transport::ParticipantFactory> factory = transport::ParticipantFactory::Load(files);
  if (!factory) return std::unexpected(factory.error());
  Result<transport::Participant> participant = factory->Create(options.profile, options.domain);
  if (!participant) return std::unexpected(participant.error());
  rt.factory = std::make_unique<transport::ParticipantFactory>(std::move(*factory));
  rt.participant = std::make_unique<transport::Participant>(std::move(*participant));
  transport::HealthOptions health;
  health.service = service;
  health.instance = options.instance.empty() ? service : options.instance;
  Result<std::unique_ptr<transport::HealthPublisher>> h =
      transport::HealthPublisher::Create(*rt.participant, health);
  if (!h) return std::unexpected(h.error());
  rt.health = std::move(*h);
  return rt;
}

const gait::Gait& Bundle::GaitOf(int step) const {
  return gaits.at(static_cast<size_t>(planning->fits().at(static_cast<size_t>(step)).gait_index));
}

Result<Bundle> LoadBundle(const ServiceOptions& options, int subintervals,
                          const tracking::KneeEnvelope& knee_limits) {
  Bundle b;
  Result<config::OfflineConfig> config = config::LoadOfflineConfig(options.config);
  if (!config) return std::unexpected(config.error());
  b.config = *config;
  Result<biped::BipedParams> params =
      config::LoadBipedParams(b.config.params_file, b.config.parameter_set);
  if (!params) return std::unexpected(params.error());
  Result<online::PlanningContext> planning =
      online::PlanningContext::Load(options.bundle, *params, subintervals);
  if (!planning) return std::unexpected(planning.error());
  b.planning = std::make_unique<online::PlanningContext>(std::move(*planning));
  Result<bundle::Manifest> manifest = bundle::ReadManifest(options.bundle);
  if (!manifest) return std::unexpected(manifest.error());
  if (Result<void> ok = bundle::VerifyFile(options.bundle, *manifest, gait::kGaitFileName,
                                           gait::kGaitFileFormatVersion);
      !ok) {
    return std::unexpected(ok.error());
  }
  Result<std::vector<gait::Gait>> gaits =
      gait::LoadGaitLibrary(std::filesystem::path(options.bundle) / gait::kGaitFileName);
  if (!gaits) return std::unexpected(gaits.error());
  b.gaits = std::move(*gaits);
  for (const stumble::StepLengthFit& f : b.planning->fits()) {
    if (f.gait_index < 0 || f.gait_index >= static_cast<int>(b.gaits.size())) {
      return Fail(options.bundle + ": fits.json names gait " + std::to_string(f.gait_index) +
                  ", not in gaits.json");
    }
  }
  if (Result<void> ok = b.planning->ConfigureSafety(
          knee_limits, config::TripObstacles(b.config, b.planning->fits(), b.gaits));
      !ok) {
    return std::unexpected(ok.error());
  }
  return b;
}

std::vector<CLI::Option*> AddKneeLimitOptions(CLI::App& app, tracking::KneeEnvelope* e) {
  return {app.add_option("--q-min", e->q_min, "Knee envelope: lowest knee angle (flexion) [rad]")
              ->capture_default_str(),
          app.add_option("--q-max", e->q_max,
                         "Knee envelope: highest knee angle (hyperextension stop) [rad]")
              ->capture_default_str(),
          app.add_option("--rate-max", e->rate_max,
                         "Knee envelope: largest |knee reference rate| [rad/s]")
              ->capture_default_str(),
          app.add_option("--torque-max", e->torque_max,
                         "Knee envelope: torque limit, clamped to ±this [N·m]")
              ->capture_default_str()};
}

int Refuse(const std::string& service, const std::string& message) {
  std::fprintf(stderr, "triprtd_%s: %s\n", service.c_str(), message.c_str());
  return 2;
}

std::optional<int> ParseArguments(CLI::App& app, int argc, char** argv,
                                  const std::string& service) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    return Refuse(service, std::string(error.what()) + " (see --help)");
  }
  return std::nullopt;
}

std::string TruncateUtf8(std::string_view text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  std::size_t end = max_bytes;
  // Back off over continuation bytes (10xxxxxx) to the start of the cut sequence.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end));
}

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool LogLimiter::Allow() {
  const auto now = std::chrono::steady_clock::now();
  if (now - window_start_ >= window_) {
    window_start_ = now;
    in_window_ = 0;
  }
  if (in_window_ < burst_) {
    ++in_window_;
    return true;
  }
  ++suppressed_;
  return false;
}

std::uint64_t LogLimiter::TakeSuppressed() {
  const std::uint64_t n = suppressed_;
  suppressed_ = 0;
  return n;
}

}  // namespace triprtd::services
