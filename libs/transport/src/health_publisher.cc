#include "triprtd/transport/health_publisher.h"

#include <utility>

namespace triprtd::transport {

namespace {

// Keys are refused when too long (fixed_string would cut them, merging two instances); the
// free-text message is simply cut to its string<256> by the generated type.
constexpr std::size_t kNameBound = 64;  // string<64> in health.idl

double UnixTimeSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

Result<std::unique_ptr<HealthPublisher>> HealthPublisher::Create(const Participant& participant,
                                                                 HealthOptions options) {
  if (options.service.empty() || options.service.size() > kNameBound || options.instance.empty() ||
      options.instance.size() > kNameBound) {
    return Fail("HealthPublisher: service and instance must be 1.." + std::to_string(kNameBound) +
                " bytes, got '" + options.service + "' / '" + options.instance + "'");
  }
  if (options.period <= std::chrono::milliseconds::zero()) {
    return Fail("HealthPublisher " + options.service + "/" + options.instance +
                ": period must be > 0 ms, got " + std::to_string(options.period.count()));
  }
  auto writer = Writer<Health>::Create(participant, options.endpoint);
  if (!writer) return std::unexpected(writer.error());
  std::unique_ptr<HealthPublisher> publisher(
      new HealthPublisher(std::move(*writer), std::move(options)));
  {
    std::lock_guard lock(publisher->mutex_);
    publisher->PublishLocked();
  }
  publisher->thread_ = std::thread([p = publisher.get()] { p->Run(); });
  return publisher;
}

HealthPublisher::HealthPublisher(Writer<Health> writer, HealthOptions options)
    : writer_(std::move(writer)), options_(std::move(options)) {
  current_.service(options_.service);
  current_.instance(options_.instance);
  current_.state(HEALTH_STARTING);
  current_.message("starting");
}

HealthPublisher::~HealthPublisher() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    current_.state(HEALTH_STOPPING);
    current_.message("stopping");
    PublishLocked();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void HealthPublisher::SetState(HealthState state, const std::string& message) {
  std::lock_guard lock(mutex_);
  current_.state(state);
  current_.message(message);
  PublishLocked();
}

void HealthPublisher::ReportError(const std::string& message) {
  std::lock_guard lock(mutex_);
  current_.errors(current_.errors() + 1);
  current_.message(message);
  PublishLocked();
}

Health HealthPublisher::last() const {
  std::lock_guard lock(mutex_);
  return current_;
}

std::uint64_t HealthPublisher::write_failures() const {
  std::lock_guard lock(mutex_);
  return write_failures_;
}

void HealthPublisher::PublishLocked() {
  // Under the mutex, so `heartbeats` increases in publication order.
  current_.heartbeats(current_.heartbeats() + 1);
  current_.t_s(UnixTimeSeconds());
  if (!writer_.Write(current_)) ++write_failures_;
}

void HealthPublisher::Run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (wake_.wait_for(lock, options_.period, [&] { return stopping_; })) break;
    PublishLocked();
  }
}

}  // namespace triprtd::transport
