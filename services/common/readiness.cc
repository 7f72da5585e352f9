#include "readiness.h"

#include <systemd/sd-daemon.h>

#include <charconv>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <spdlog/spdlog.h>

#include "triprtd/transport/endpoint.h"

namespace triprtd::services {

namespace {
const char* StateName(HealthState state) {
  switch (state) {
    case HEALTH_STARTING: return "STARTING";
    case HEALTH_OK: return "OK";
    case HEALTH_DEGRADED: return "DEGRADED";
    case HEALTH_ERROR: return "ERROR";
    case HEALTH_STOPPING: return "STOPPING";
  }
  return "unknown";
}

std::string Joined(const std::vector<InputGate::Input>& inputs, bool only_unmatched) {
  std::string out;
  for (const InputGate::Input& in : inputs) {
    const int matched = in.matched_writers();
    if (only_unmatched && matched >= in.writers) continue;
    out += (out.empty() ? "" : ", ") + in.topic;
    if (in.writers > 1)
      out += only_unmatched
                 ? " (" + std::to_string(matched) + " of " + std::to_string(in.writers) + ")"
                 : " (" + std::to_string(in.writers) + " writers)";
  }
  return out;
}
}  // namespace

InputGate::InputGate(std::string service, std::vector<Input> inputs, std::chrono::milliseconds wait,
                     const std::string& serving)
    : service_(std::move(service)),
      inputs_(std::move(inputs)),
      wait_(wait),
      until_(std::chrono::steady_clock::now() + wait) {
  spdlog::info("{}: {}; Health says OK once {} {} a writer", service_, serving,
               Joined(inputs_, false), inputs_.size() == 1 ? "has" : "have");
}

bool InputGate::Opens() {
  if (open_) return false;
  const std::string missing = Joined(inputs_, true);
  if (!missing.empty() && std::chrono::steady_clock::now() < until_) return false;
  open_ = true;
  if (!missing.empty()) {
    spdlog::warn("{}: no writer of {} after {} ms; Health says OK anyway", service_, missing,
                 wait_.count());
  }
  return true;
}

void AnnounceReady(transport::HealthPublisher* health, const std::string& message) {
  if (health == nullptr) return;
  const Health last = health->last();
  health->SetState(HEALTH_OK, last.errors() > 0 ? last.message().to_string() : message);
  // The same moment for the supervisor (triprtd_launch, or systemd with Type=notify): its
  // respawn-to-ready time is measured to here. Without $NOTIFY_SOCKET this does nothing.
  static std::once_flag notified;
  std::call_once(notified, [] { (void)sd_notify(0, "READY=1"); });
}

Result<std::vector<HealthyNeed>> ParseHealthyNeeds(const std::string& text) {
  std::vector<HealthyNeed> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    HealthyNeed need;
    const size_t star = item.find('*');
    need.service = item.substr(0, star);
    if (star != std::string::npos) {
      const std::string n = item.substr(star + 1);
      const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), need.count);
      if (ec != std::errc() || end != n.data() + n.size() || need.count < 1) {
        return Fail("'" + item + "': the count after * must be a whole number >= 1");
      }
    }
    if (need.service.empty()) return Fail("'" + item + "': no service name");
    out.push_back(need);
  }
  return out;
}

Result<void> WaitForHealthy(const transport::Participant& participant,
                            const std::vector<HealthyNeed>& needs,
                            std::chrono::milliseconds timeout, const transport::StopSignal* stop) {
  if (needs.empty()) return {};
  auto reader = transport::Reader<Health>::Create(participant);
  if (!reader) return std::unexpected(reader.error());
  // The latest state of each (service, instance); Health is keep-last-1 per instance and
  // transient local, so a sample published before this reader existed still comes.
  std::map<std::pair<std::string, std::string>, HealthState> latest;
  const auto met = [&](const HealthyNeed& need) {
    int serving = 0;
    for (const auto& [key, state] : latest) {
      serving += key.first == need.service && (state == HEALTH_OK || state == HEALTH_DEGRADED);
    }
    return serving >= need.count;
  };
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (const Health& h : reader->Take())
      latest[{h.service().to_string(), h.instance().to_string()}] = h.state();
    bool all = true;
    for (const HealthyNeed& need : needs) all = all && met(need);
    if (all) return {};
    if (std::chrono::steady_clock::now() >= deadline || (stop != nullptr && stop->stop_requested()))
      break;
    reader->WaitFor(std::chrono::milliseconds(20));
  }
  std::string why;
  for (const HealthyNeed& need : needs) {
    if (met(need)) continue;
    std::string seen;
    for (const auto& [key, state] : latest) {
      if (key.first != need.service) continue;
      seen += (seen.empty() ? "" : ", ") + key.second + " " + StateName(state);
    }
    why += (why.empty() ? "" : "; ") + need.service + " (need " + std::to_string(need.count) +
           " serving, seen: " + (seen.empty() ? "none" : seen) + ")";
  }
  return Fail("not ready after " + std::to_string(timeout.count()) + " ms: " + why);
}

}  // namespace triprtd::services
