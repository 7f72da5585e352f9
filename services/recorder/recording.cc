#include "recording.h"

#include <cstdio>
#include <optional>

#include "triprtd/common/check.h"
#include "triprtd/idl/schema.h"

namespace triprtd::services {

namespace fs = std::filesystem;

struct Recording::State {
  RecordingOptions options;
  std::optional<mcap::Writer> writer;
  int file_index = 0;
  std::uint64_t file_first_log_time = 0;
  bool file_has_messages = false;
  std::map<std::string, std::uint16_t> channels;  // of the open file, by topic
  std::vector<fs::path> files;
  std::map<std::string, TopicTotals> totals;
  std::uint64_t bytes = 0;
  std::uint64_t messages = 0;
  std::uint64_t first_log_time = 0, last_log_time = 0;
  std::uint32_t sequence = 0;

  bool splitting() const { return options.split_bytes > 0 || options.split_seconds > 0; }
  fs::path CurrentPath() const {
    return splitting() ? SplitFileName(options.out, file_index) : options.out;
  }

  Result<void> OpenFile() {
    auto opened = mcap::Writer::Open(CurrentPath(), options.mcap);
    if (!opened) return std::unexpected(opened.error());
    writer.emplace(std::move(*opened));
    channels.clear();
    file_has_messages = false;
    if (Result<void> ok = writer->AddMetadata({"triprtd", options.metadata}); !ok) return ok;
    return {};
  }

  Result<void> CloseFile() {
    if (!writer) return {};
    if (Result<void> ok = writer->Close(); !ok) return ok;
    files.push_back(writer->path());
    writer.reset();
    return {};
  }

  bool FileIsFull(std::uint64_t log_time_ns) const {
    if (!file_has_messages || !writer) return false;
    if (options.split_bytes > 0 && writer->bytes_written() >= options.split_bytes) return true;
    return options.split_seconds > 0 &&
           static_cast<double>(log_time_ns - file_first_log_time) * 1e-9 >= options.split_seconds;
  }

  Result<std::uint16_t> ChannelFor(const RecordedTopic& topic) {
    if (auto it = channels.find(topic.topic); it != channels.end()) return it->second;
    const std::string_view text = idl::SchemaText(topic.type_name);
    TRIPRTD_THROW_UNLESS(!text.empty(), "no embedded IDL schema for type " << topic.type_name);
    TRIPRTD_THROW_UNLESS(writer.has_value(), "Recording: a channel asked for with no open file");
    auto schema = writer->AddSchema(topic.type_name, "omgidl", std::string(text));
    if (!schema) return std::unexpected(schema.error());
    auto channel = writer->AddChannel(*schema, topic.topic, "cdr",
                                      {{"dds_type", topic.type_name},
                                       {"dds_keyed", topic.keyed ? "true" : "false"},
                                       {"qos_profile", topic.qos_profile}});
    if (!channel) return std::unexpected(channel.error());
    channels[topic.topic] = *channel;
    return *channel;
  }
};

fs::path SplitFileName(const fs::path& out, int index) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%03d", index);
  fs::path name = out.parent_path() / (out.stem().string() + suffix);
  name += out.extension().empty() ? fs::path(".mcap") : out.extension();
  return name;
}

Recording::Recording(std::unique_ptr<State> state) : state_(std::move(state)) {}
Recording::Recording(Recording&&) noexcept = default;
Recording& Recording::operator=(Recording&&) noexcept = default;
Recording::~Recording() {
  if (state_) (void)state_->CloseFile();
}

Result<Recording> Recording::Open(RecordingOptions options) {
  if (options.out.empty()) return Fail("recording: --out: no file name given");
  const fs::path dir =
      options.out.parent_path().empty() ? fs::path(".") : options.out.parent_path();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    return Fail("recording: --out " + options.out.string() + ": cannot create the directory " +
                dir.string() + (ec ? " (" + ec.message() + ")" : ""));
  }
  if (options.split_seconds < 0) return Fail("recording: --split-seconds must be >= 0");
  auto state = std::make_unique<State>();
  state->options = std::move(options);
  if (Result<void> ok = state->OpenFile(); !ok) return std::unexpected(ok.error());
  return Recording(std::move(state));
}

Result<void> Recording::Write(const RecordedTopic& topic, std::span<const std::uint8_t> payload,
                              std::uint64_t log_time_ns, std::uint64_t publish_time_ns) {
  State& s = *state_;
  if (!s.writer) return Fail("recording: write after Close");
  if (s.FileIsFull(log_time_ns)) {
    if (Result<void> ok = s.CloseFile(); !ok) return ok;
    ++s.file_index;
    if (Result<void> ok = s.OpenFile(); !ok) return ok;
  }
  auto channel = s.ChannelFor(topic);
  if (!channel) return std::unexpected(channel.error());
  if (!s.file_has_messages) {
    s.file_has_messages = true;
    s.file_first_log_time = log_time_ns;
  }
  mcap::Message m;
  m.channel_id = *channel;
  m.sequence = s.sequence++;
  m.log_time_ns = log_time_ns;
  m.publish_time_ns = publish_time_ns;
  m.data.assign(payload.begin(), payload.end());
  if (Result<void> ok = s.writer->Write(m); !ok) return ok;
  TopicTotals& t = s.totals[topic.topic];
  if (t.messages == 0) t.first_log_time_ns = log_time_ns;
  t.last_log_time_ns = log_time_ns;
  ++t.messages;
  t.bytes += payload.size();
  s.bytes += payload.size();
  if (s.messages == 0) s.first_log_time = log_time_ns;
  s.last_log_time = log_time_ns;
  ++s.messages;
  return {};
}

Result<void> Recording::Close() { return state_->CloseFile(); }
const std::vector<fs::path>& Recording::files() const { return state_->files; }
const std::map<std::string, Recording::TopicTotals>& Recording::totals() const {
  return state_->totals;
}
std::map<std::string, std::uint64_t> Recording::counts() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [topic, t] : state_->totals) out[topic] = t.messages;
  return out;
}
std::uint64_t Recording::bytes() const { return state_->bytes; }
double Recording::log_span_s() const {
  return static_cast<double>(state_->last_log_time - state_->first_log_time) * 1e-9;
}

}  // namespace triprtd::services
