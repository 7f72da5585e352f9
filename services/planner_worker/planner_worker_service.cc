#include "planner_worker_service.h"

#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include "readiness.h"

#include "wire.h"

namespace triprtd::services {

Result<std::unique_ptr<PlannerWorkerService>> PlannerWorkerService::Create(
    const online::PlanningContext& context, const transport::Participant& participant,
    transport::HealthPublisher* health, const Settings& settings) {
  if (settings.subintervals < 1) {
    return Fail("--subintervals: must be >= 1, got " + std::to_string(settings.subintervals));
  }
  if (settings.worker_id < 0 || settings.worker_id >= settings.subintervals) {
    return Fail("--worker-id: " + std::to_string(settings.worker_id) + " is not in [0, " +
                std::to_string(settings.subintervals) + ")");
  }
  auto requests = transport::Reader<PlanRequest>::Create(participant, settings.requests);
  if (!requests) return std::unexpected(requests.error());
  auto results = transport::Writer<PlanResult>::Create(participant, settings.results);
  if (!results) return std::unexpected(results.error());
  return std::unique_ptr<PlannerWorkerService>(new PlannerWorkerService(
      context, std::move(*requests), std::move(*results), health, settings));
}

PlannerWorkerService::PlannerWorkerService(const online::PlanningContext& context,
                                           transport::Reader<PlanRequest> requests,
                                           transport::Writer<PlanResult> results,
                                           transport::HealthPublisher* health,
                                           const Settings& settings)
    : core_(context, settings.worker_id,
            reach::UniformSubinterval(settings.worker_id, settings.subintervals)),
      requests_(std::move(requests)),
      results_(std::move(results)),
      health_(health),
      settings_(settings) {}

void PlannerWorkerService::Handle(const PlanRequest& request,
                                  std::chrono::steady_clock::time_point taken) {
  const online::PlanRequestData data = planner_worker::FromWire(request);
  online::PlanResultData result;
  try {
    if (settings_.messaging_only) {
      result.request_id = data.request_id;
      result.worker_id = core_.worker_id();
      result.kp_lo = core_.kp().lo;
      result.kp_hi = core_.kp().hi;
      result.status = planner::PlanStatus::kDeadline;
      result.detail = "not planned: --messaging-only (the latency floor benchmark)";
    } else {
      result =
          core_.Handle(data);  // never throws for wire input; anything else must not end the worker
    }
  } catch (const std::exception& error) {
    result = online::PlanResultData{};
    result.request_id = data.request_id;
    result.worker_id = core_.worker_id();
    result.kp_lo = core_.kp().lo;
    result.kp_hi = core_.kp().hi;
    result.status = planner::PlanStatus::kBadInput;
    result.detail = std::string("worker error: ") + error.what();
  }
  ++stats_.requests;
  if (result.feasible()) ++stats_.feasible;
  if (result.status == planner::PlanStatus::kBadInput) {
    ++stats_.bad_input;
    const std::string message = "worker " + std::to_string(core_.worker_id()) + ": PlanRequest " +
                                std::to_string(request.request_id()) + " (trial " +
                                std::to_string(request.trial_id()) +
                                ") is bad input: " + result.detail;
    if (warn_limit_.Allow()) {
      const std::uint64_t more = warn_limit_.TakeSuppressed();
      if (more > 0) {
        spdlog::warn("planner_worker: {} ({} more suppressed)", message, more);
      } else {
        spdlog::warn("planner_worker: {}", message);
      }
    }
    if (health_ != nullptr) health_->ReportError(message);
  }
  // total_us: taken from the reader → handed to the writer (WorkerCore timed only its part).
  result.total_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - taken).count();
  const PlanResult wire = planner_worker::ToWire(result, data.solver);
  if (Result<void> ok = results_.Write(wire); !ok) {
    ++stats_.write_failures;
    spdlog::error("planner_worker: worker {}: {}", core_.worker_id(), ok.error().message);
    if (health_ != nullptr) health_->ReportError(ok.error().message);
    return;
  }
  spdlog::debug("planner_worker: worker {} request {} trial {}: {} k_p* {} margin {} m, {:.0f} us",
                core_.worker_id(), request.request_id(), request.trial_id(),
                planner::ToString(result.status), result.kp_star, result.margin, result.total_us);
}

bool PlannerWorkerService::Poll(std::chrono::nanoseconds timeout) {
  if (!requests_.WaitFor(timeout)) return false;
  bool any = false;
  // One at a time, so each request's total_us starts when it is taken.
  for (;;) {
    std::vector<PlanRequest> one = requests_.Take(1);
    if (one.empty()) break;
    any = true;
    Handle(one.front(), std::chrono::steady_clock::now());
  }
  return any;
}

std::string PlannerWorkerService::ServingMessage() const {
  const reach::Subinterval& kp = core_.kp();
  return "serving K_p [" + std::to_string(kp.lo) + ", " + std::to_string(kp.hi) + "] as worker " +
         std::to_string(core_.worker_id());
}

void PlannerWorkerService::SetReady() {
  const std::string message = ServingMessage();
  AnnounceReady(health_, message);
  spdlog::info("planner_worker: {}", message);
}

void PlannerWorkerService::Run(transport::StopSignal& stop) {
  InputGate gate("planner_worker", {{"PlanRequest", [this] { return requests_.matched(); }}},
                 kInputWait, ServingMessage());
  while (!stop.stop_requested()) {
    if (gate.Opens()) SetReady();
    Poll(std::chrono::milliseconds(50));
  }
  spdlog::info(
      "planner_worker: worker {} stopping: {} requests ({} feasible, {} bad input), {} write "
      "failures",
      core_.worker_id(), stats_.requests, stats_.feasible, stats_.bad_input, stats_.write_failures);
}

}  // namespace triprtd::services
