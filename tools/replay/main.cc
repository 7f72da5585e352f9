// triprtd_replay: plays MCAP recordings back onto the DDS topics, and describes them (README.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "recorded_messages.h"
#include "report_command.h"
#include "triprtd/common/file_io.h"
#include "triprtd/mcap/mcap.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/raw_endpoint.h"
#include "triprtd/transport/stop_signal.h"

namespace {

using namespace triprtd;
namespace fs = std::filesystem;

int Refuse(const std::string& message) {
  std::fprintf(stderr, "triprtd_replay: %s\n", message.c_str());
  return 2;
}

// ---- info ----

nlohmann::json InfoJson(const fs::path& file, const mcap::Info& info) {
  nlohmann::json channels = nlohmann::json::array();
  std::map<std::uint16_t, std::string> schema_names;
  for (const auto& s : info.schemas) schema_names[s.id] = s.name;
  for (const auto& c : info.channels) {
    const auto count = info.statistics.channel_message_counts.contains(c.id)
                           ? info.statistics.channel_message_counts.at(c.id)
                           : 0;
    channels.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"type", schema_names[c.schema_id]},
                        {"encoding", c.message_encoding},
                        {"messages", count},
                        {"metadata", c.metadata}});
  }
  nlohmann::json metadata = nlohmann::json::object();
  for (const auto& m : info.metadata) metadata[m.name] = m.entries;
  nlohmann::json schemas = nlohmann::json::array();
  for (const auto& x : info.schemas) {
    schemas.push_back({{"id", x.id}, {"name", x.name}, {"encoding", x.encoding}});
  }
  nlohmann::json attachments = nlohmann::json::array();
  for (const auto& a : info.attachments) {
    attachments.push_back({{"name", a.name},
                           {"media_type", a.media_type},
                           {"size", a.data_size},
                           {"log_time_ns", a.log_time_ns},
                           {"create_time_ns", a.create_time_ns},
                           {"offset", a.offset}});
  }
  const auto& st = info.statistics;
  const double duration =
      st.message_count > 0
          ? static_cast<double>(st.message_end_time_ns - st.message_start_time_ns) * 1e-9
          : 0.0;
  return {{"file", file.string()},
          {"summary", info.has_summary},
          {"truncated_bytes", info.truncated_bytes},
          {"library", info.library},
          {"messages", st.message_count},
          {"start_ns", st.message_start_time_ns},
          {"end_ns", st.message_end_time_ns},
          {"duration_s", duration},
          {"chunks", st.chunk_count},
          {"compression", info.chunks.empty() ? std::string("") : info.chunks.front().compression},
          {"schemas", schemas},
          {"channels", channels},
          {"metadata", metadata},
          {"attachments", attachments}};
}

void PrintInfo(const nlohmann::json& j) {
  std::printf("%s\n", j["file"].get<std::string>().c_str());
  std::printf("  summary: %s   library: %s   chunks: %llu (%s)\n",
              j["summary"].get<bool>() ? "yes" : "no (scanned)",
              j["library"].get<std::string>().c_str(), j["chunks"].get<unsigned long long>(),
              j["compression"].get<std::string>().empty()
                  ? "uncompressed"
                  : j["compression"].get<std::string>().c_str());
  if (j["truncated_bytes"].get<std::uint64_t>() > 0) {
    std::printf("  TRUNCATED: %llu trailing bytes ignored\n",
                j["truncated_bytes"].get<unsigned long long>());
  }
  std::printf("  messages: %llu   duration: %.3f s\n", j["messages"].get<unsigned long long>(),
              j["duration_s"].get<double>());
  std::printf("  %-16s %-26s %-6s %10s\n", "topic", "type", "enc", "messages");
  for (const auto& c : j["channels"]) {
    std::printf("  %-16s %-26s %-6s %10llu\n", c["topic"].get<std::string>().c_str(),
                c["type"].get<std::string>().c_str(), c["encoding"].get<std::string>().c_str(),
                c["messages"].get<unsigned long long>());
  }
  for (const auto& [name, entries] : j["metadata"].items()) {
    std::printf("  metadata '%s':\n", name.c_str());
    for (const auto& [k, v] : entries.items())
      std::printf("    %-20s %s\n", k.c_str(), v.get<std::string>().c_str());
  }
  for (const auto& a : j["attachments"]) {
    std::printf("  attachment '%s' (%s): %llu bytes, log time %llu ns\n",
                a["name"].get<std::string>().c_str(), a["media_type"].get<std::string>().c_str(),
                a["size"].get<unsigned long long>(), a["log_time_ns"].get<unsigned long long>());
  }
}

// ---- attachments ----

// Lists a file's attachments; with `extract_dir`, writes each one's bytes there under the last
// component of its name (an attachment named "../x" or "" is refused, never written outside).
int RunAttachments(const std::string& file, const std::string& extract_dir) {
  auto reader = mcap::Reader::Open(file);
  if (!reader) return Refuse(reader.error().message);
  auto info = reader->ReadInfo();
  if (!info) return Refuse(info.error().message);
  std::set<std::string> written;
  for (const mcap::AttachmentInfo& where : info->attachments) {
    std::printf("%s\t%s\t%llu bytes\tlog time %llu ns\n", where.name.c_str(),
                where.media_type.c_str(), static_cast<unsigned long long>(where.data_size),
                static_cast<unsigned long long>(where.log_time_ns));
    if (extract_dir.empty()) continue;
    const std::string leaf = fs::path(where.name).filename().string();
    if (leaf.empty() || leaf == "." || leaf == "..") {
      return Refuse(file + ": attachment at offset " + std::to_string(where.offset) + " named '" +
                    where.name + "' has no file name to extract to");
    }
    if (!written.insert(leaf).second) {
      return Refuse(file + ": two attachments would be extracted to " + leaf);
    }
    auto attachment = reader->ReadAttachment(where);
    if (!attachment) return Refuse(attachment.error().message);
    const std::string bytes(attachment->data.begin(), attachment->data.end());
    if (Result<void> ok = WriteFileAtomically(fs::path(extract_dir) / leaf, bytes); !ok) {
      return Refuse(ok.error().message);
    }
  }
  if (!extract_dir.empty()) {
    std::printf("extracted %zu attachment(s) to %s\n", written.size(), extract_dir.c_str());
  }
  return 0;
}

int RunInfo(const std::vector<std::string>& files, bool json, bool allow_truncated, bool check) {
  nlohmann::json all = nlohmann::json::array();
  for (const auto& f : files) {
    auto reader = mcap::Reader::Open(f, mcap::ReadOptions{allow_truncated});
    if (!reader) return Refuse(reader.error().message);
    auto info = reader->ReadInfo();
    if (!info) return Refuse(info.error().message);
    if (check) {
      // The summary alone says nothing about the chunks: read every message (CRCs checked).
      Result<void> read =
          reader->ForEachMessage([](const auto&, const auto*, const auto&) { return true; });
      if (!read) return Refuse(read.error().message);
    }
    nlohmann::json j = InfoJson(f, *info);
    if (json) {
      all.push_back(j);
    } else {
      PrintInfo(j);
    }
  }
  if (json) std::cout << all.dump(2) << "\n";
  return 0;
}

// ---- compare ----

// Per topic, the payloads of two recordings byte for byte: in order for an unkeyed topic; as a
// multiset for a keyed one, whose order DDS defines only per instance (a reader takes instance
// by instance), so two recordings of one stream may interleave its instances differently.
int RunCompare(const std::string& a, const std::string& b, const std::vector<std::string>& topics) {
  replay::Selection selection;
  selection.topic_patterns = topics;
  auto ra = replay::LoadRecordedMessages({a}, selection);
  if (!ra) return Refuse(ra.error().message);
  auto rb = replay::LoadRecordedMessages({b}, selection);
  if (!rb) return Refuse(rb.error().message);
  bool same = true;
  std::printf("%-16s %10s %10s  %s\n", "topic", "messages A", "messages B", "payloads");
  for (const replay::TopicComparison& t : replay::ComparePayloads(*ra, *rb)) {
    same &= t.equal;
    const std::string verdict =
        t.equal   ? (t.keyed ? "identical (keyed: compared as a set)" : "identical")
        : t.keyed ? "differ (as a set)"
                  : "differ from message " + std::to_string(t.first_difference);
    std::printf("%-16s %10zu %10zu  %s\n", t.topic.c_str(), t.messages_a, t.messages_b,
                verdict.c_str());
  }
  std::printf("%s\n", same ? "identical payloads on every topic" : "recordings differ");
  return same ? 0 : 1;
}

// ---- play ----

struct PlayOptions {
  std::vector<std::string> files;
  replay::Selection selection;
  double rate = 1.0;
  bool fast = false;
  int loops = 1;  // 0: until stopped
  int wait_for_readers = 0;
  double wait_timeout_s = 30;
  double settle_s = 1.0;
  double ack_timeout_s = 30;
  std::string profiles;
  std::vector<std::string> extra_profiles;
  std::string profile = transport::kLoopbackUdpProfile;
  std::uint32_t domain = 0;
  std::string instance;  ///< a name for logs (the launcher passes one)
};

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

// Holds the first message back until every topic has o.wait_for_readers matched readers and
// then o.settle_s more; the exit code if play must end here (refused, or stopped).
std::optional<int> AwaitReaders(const PlayOptions& o,
                                const std::vector<transport::RawWriter>& writers,
                                transport::StopSignal& stop) {
  if (o.wait_for_readers <= 0) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + Seconds(o.wait_timeout_s);
  for (const auto& w : writers) {
    const auto left =
        std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  deadline - std::chrono::steady_clock::now()));
    if (!w.WaitForMatched(o.wait_for_readers, left)) {
      return Refuse("topic '" + w.topic() + "': " + std::to_string(w.matched()) + " of " +
                    std::to_string(o.wait_for_readers) + " readers matched after " +
                    std::to_string(o.wait_timeout_s) + " s");
    }
  }
  // A writer's match says this writer has discovered the reader, not that the reader has
  // discovered this writer, and DDS gives a writer no signal of the second. A volatile reader
  // that matches later takes only what is written after (some vendors skip what came before
  // the writer's first heartbeat), so samples written in between are lost to it while every
  // acknowledgment here still succeeds. The second discovery follows the first by one SEDP
  // exchange (milliseconds on loopback, up to ~0.2 s measured on a loaded 2-core machine):
  // hold the first sample back that long again, then check that no reader went away.
  if (o.settle_s > 0 && stop.WaitFor(Seconds(o.settle_s))) {
    std::fprintf(stderr,
                 "triprtd_replay: stopped before the first message; published 0 messages\n");
    return 0;
  }
  for (const auto& w : writers) {
    if (w.matched() < o.wait_for_readers) {
      return Refuse("topic '" + w.topic() + "': " + std::to_string(w.matched()) + " of " +
                    std::to_string(o.wait_for_readers) + " readers still matched after " +
                    std::to_string(o.settle_s) + " s of settling");
    }
  }
  std::fprintf(stderr, "triprtd_replay: every topic has %d matched reader(s)\n",
               o.wait_for_readers);
  return std::nullopt;
}

int RunPlay(const PlayOptions& o) {
  auto stop = transport::StopSignal::Install();
  if (!stop) return Refuse(stop.error().message);
  auto recording = replay::LoadRecordedMessages({o.files.begin(), o.files.end()}, o.selection);
  if (!recording) return Refuse(recording.error().message);
  std::vector<fs::path> profile_files{o.profiles.empty() ? transport::DefaultProfilesFile()
                                                         : fs::path(o.profiles)};
  for (const auto& e : o.extra_profiles) profile_files.emplace_back(e);
  auto factory = transport::ParticipantFactory::Load(profile_files);
  if (!factory) return Refuse(factory.error().message);
  auto participant = factory->Create(o.profile, o.domain);
  if (!participant) return Refuse(participant.error().message);
  std::vector<transport::RawWriter> writers;
  for (const replay::RecordedTopic& t : recording->topics) {
    const transport::TopicInfo* known = transport::FindTopic(t.name);
    if (known == nullptr || known->type_name != t.type_name) {
      return Refuse("recorded topic '" + t.name + "' (type " + t.type_name +
                    ") is not one of the system's topics; leave it out with --topics");
    }
    auto writer = transport::RawWriter::Create(*participant, t.name);
    if (!writer) return Refuse(writer.error().message);
    writers.push_back(std::move(*writer));
  }
  if (std::optional<int> code = AwaitReaders(o, writers, **stop)) return *code;
  const std::size_t n = recording->messages.size();
  std::fprintf(stderr, "triprtd_replay: %zu messages on %zu topics, %s\n", n, writers.size(),
               o.fast ? "as fast as possible" : ("rate " + std::to_string(o.rate)).c_str());
  std::uint64_t published = 0;
  for (int loop = 0; (o.loops == 0 || loop < o.loops) && !(*stop)->stop_requested(); ++loop) {
    const auto t0 = std::chrono::steady_clock::now();
    auto last_progress = t0;
    for (std::size_t i = 0; i < n && !(*stop)->stop_requested(); ++i) {
      const replay::RecordedMessage& m = recording->messages[i];
      if (!o.fast) {
        // Waiting on the stop signal, not sleeping: SIGINT ends a long gap at once.
        const auto due =
            t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                     std::chrono::duration<double>(replay::DueSeconds(*recording, m, o.rate)));
        const auto now = std::chrono::steady_clock::now();
        if (due > now && (*stop)->WaitFor(due - now)) break;
      }
      if (Result<void> ok = writers[static_cast<std::size_t>(m.topic)].Write(m.payload); !ok) {
        return Refuse(ok.error().message);
      }
      ++published;
      if (std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(5)) {
        last_progress = std::chrono::steady_clock::now();
        std::fprintf(stderr, "triprtd_replay: loop %d: %zu / %zu\n", loop + 1, i + 1, n);
      }
    }
  }
  // Nothing lost at exit: every matched reader has acknowledged every sample.
  for (const auto& w : writers) {
    if (!w.WaitForAcknowledgments(Seconds(o.ack_timeout_s))) {
      std::fprintf(stderr,
                   "triprtd_replay: topic '%s': not every reader acknowledged within %.0f s\n",
                   w.topic().c_str(), o.ack_timeout_s);
      return 1;
    }
  }
  std::fprintf(stderr, "triprtd_replay: published %llu messages\n",
               static_cast<unsigned long long>(published));
  return 0;
}

// `play`'s options into *out (which must outlive the parse).
CLI::App* AddPlayCommand(CLI::App& app, PlayOptions* out) {
  CLI::App* play = app.add_subcommand("play", "Publish the recorded payloads on their topics");
  PlayOptions& o = *out;
  play->add_option("files", o.files, "MCAP files, played as one recording")
      ->required()
      ->check(CLI::ExistingFile);
  play->add_option("--topics", o.selection.topic_patterns,
                   "only topics fully matching any of these regexes");
  play->add_option("--start", o.selection.start_s, "skip the first S seconds of the recording")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  play->add_option("--duration", o.selection.duration_s,
                   "only the S seconds after --start (0: to the end)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  play->add_option("--rate", o.rate, "time scale: 2 plays twice as fast")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  play->add_flag("--fast", o.fast, "as fast as possible (keeps the order, not the timing)");
  auto* loops = play->add_option("--loops", o.loops, "times to play it; 0: until SIGINT/SIGTERM")
                    ->capture_default_str()
                    ->check(CLI::NonNegativeNumber);
  play->add_flag_callback(
          "--loop", [&o] { o.loops = 0; }, "play until SIGINT/SIGTERM (same as --loops 0)")
      ->excludes(loops);
  play->add_option("--wait-for-readers", o.wait_for_readers,
                   "before playing, wait for N readers on every topic")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  play->add_option("--wait-timeout", o.wait_timeout_s,
                   "... for at most this long [s], all topics together")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  play->add_option("--settle", o.settle_s,
                   "after every topic has its readers, wait this long before the first message, "
                   "so each reader has matched this writer on its side too [s]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  play->add_option("--ack-timeout", o.ack_timeout_s,
                   "at the end, wait this long for readers to acknowledge [s]")
      ->capture_default_str();
  play->add_option("--profiles", o.profiles,
                   "XML profiles file (default: $TRIPRTD_DDS_PROFILES or deploy/dds/profiles.xml)");
  play->add_option("--extra-profiles", o.extra_profiles, "further XML profile files (site files)");
  play->add_option("--profile", o.profile, "participant profile")->capture_default_str();
  play->add_option("--instance", o.instance, "a name for logs (the launcher passes one)");
  play->add_option("--domain", o.domain, "DDS domain id")
      ->capture_default_str()
      ->check(CLI::Range(0u, transport::kMaxDomainId));

  return play;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "TRIP-RTD replay: publishes MCAP recordings back onto their DDS topics, describes and "
      "compares them, and accounts for what a deployment run sent"};
  app.require_subcommand(1);

  CLI::App* info =
      app.add_subcommand("info", "List topics, types, message counts, duration and metadata");
  std::vector<std::string> info_files;
  bool json = false;
  bool allow_truncated = false;
  info->add_option("files", info_files, "MCAP files")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", json, "print JSON instead of a table");
  info->add_flag("--allow-truncated", allow_truncated,
                 "describe a file cut short (e.g. a crashed recorder's .part)");
  bool check = false;
  info->add_flag("--check", check, "also read every message, checking chunk and data CRCs");

  CLI::App* compare = app.add_subcommand(
      "compare", "Compare two recordings' payloads per topic (exit 1 if they differ)");
  std::string compare_a, compare_b;
  std::vector<std::string> compare_topics;
  compare->add_option("a", compare_a, "first MCAP file")->required()->check(CLI::ExistingFile);
  compare->add_option("b", compare_b, "second MCAP file")->required()->check(CLI::ExistingFile);
  compare->add_option("--topics", compare_topics,
                      "only topics fully matching any of these regexes");

  CLI::App* attachments =
      app.add_subcommand("attachments", "List a recording's attachments, or extract them");
  std::string attachments_file, extract_dir;
  attachments->add_option("file", attachments_file, "MCAP file")
      ->required()
      ->check(CLI::ExistingFile);
  attachments->add_option("--extract", extract_dir, "write each attachment's bytes into DIR")
      ->check(CLI::ExistingDirectory);

  PlayOptions o;
  AddPlayCommand(app, &o);

  const replay::ReportCommands reports(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Refuse(e.what());
  }
  if (info->parsed()) return RunInfo(info_files, json, allow_truncated, check);
  if (compare->parsed()) return RunCompare(compare_a, compare_b, compare_topics);
  if (attachments->parsed()) return RunAttachments(attachments_file, extract_dir);
  if (std::optional<int> status = reports.RunParsed()) return *status;
  return RunPlay(o);
}
