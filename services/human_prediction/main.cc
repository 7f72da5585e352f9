// triprtd_human_prediction: the human-response predictor as a DDS service (README.md).
// StumbleEvent in, HumanPrediction (the K̄h the planner certifies) out.
#include <exception>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "human_prediction_service.h"
#include "service_support.h"

namespace {

int Run(int argc, char** argv) {
  using namespace triprtd;
  const std::string name = "human_prediction";
  CLI::App app{"TRIP-RTD human prediction: predicts K_h for each StumbleEvent (oracle or noisy)"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options, /*bundle_options=*/false);
  std::string predictor = "oracle";
  double width = 0.1;
  double miss_rate = 0.0;
  std::uint64_t seed = 1;
  app.add_option("--predictor", predictor,
                 "oracle: the trial's own K_h subinterval; noisy: width W around k_h")
      ->capture_default_str()
      ->check(CLI::IsMember({"oracle", "noisy"}));
  app.add_option("--width", width,
                 "noisy: interval width W, in (0, 1] (<= 0.5 - 1e-6 if --miss-rate > 0)")
      ->capture_default_str();
  app.add_option("--miss-rate", miss_rate, "noisy: probability R in [0, 1] that K_h misses k_h")
      ->capture_default_str();
  app.add_option("--seed", seed,
                 "noisy: seed S (a prediction is a function of S, the request id and k_h)")
      ->capture_default_str();
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, name)) return *rc;
  std::unique_ptr<online::HumanPredictor> model;
  if (predictor == "noisy") {
    try {
      model = std::make_unique<online::NoisyPredictor>(width, miss_rate, seed);
    } catch (const std::exception& error) {
      return services::Refuse(name, std::string("--width/--miss-rate: ") + error.what());
    }
  } else {
    model = std::make_unique<online::OraclePredictor>();
  }
  try {
    Result<services::ServiceRuntime> rt = services::StartService(options, name);
    if (!rt) return services::Refuse(name, rt.error().message);
    auto service = services::HumanPredictionService::Create(std::move(model), *rt->participant,
                                                            rt->health.get());
    if (!service) return services::Refuse(name, service.error().message);
    spdlog::info(
        "human_prediction: domain {}, profile {}, predictor {} (width {}, miss rate {}, seed {})",
        options.domain, options.profile, predictor, width, miss_rate, seed);
    (*service)->Run(*rt->stop);
  } catch (const std::exception& error) {
    spdlog::critical("human_prediction: {}", error.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return triprtd::services::Guarded("triprtd_human_prediction", [&] { return Run(argc, argv); });
}
