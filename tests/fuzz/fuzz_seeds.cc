// Writes the seed corpora of the fuzz targets that have no committed seed files:
//   fuzz_seeds OUT_DIR
// OUT_DIR/mcap_reader/*.mcap: small recordings (chunked with and without zstd, no summary,
// no messages) from the MCAP tests' sample writer; OUT_DIR/topic_<Type>/*.cdr: sample messages
// of every DDS topic, encoded by the TopicDataType the readers use.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "compression_internal.h"
#include "fuzz_topics.h"
#include "mcap_samples.h"

namespace triprtd::fuzz {
namespace {

namespace fs = std::filesystem;

template <typename T>
bool WriteSample(const fs::path& dir, const std::string& name, T sample) {
  const auto type = ReaderType<T>();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(&sample)());
  if (!type->serialize(&sample, &payload)) return false;
  fs::create_directories(dir);
  std::ofstream out(dir / (name + ".cdr"), std::ios::binary);
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  return static_cast<bool>(out);
}

bool WriteTopics(const fs::path& out) {
  bool ok = true;
  const std::array<double, 5> q{0.1, -0.2, 3.3, -0.4, 0.25}, qd{1.0, -2.0, 0.5, 0.0, -0.75};

  SensorState s;
  s.trial_id(1);
  s.tick(3);
  s.t_s(0.01);
  s.q_rad(q);
  s.qd_rad_s(qd);
  s.theta_rad(0.2);
  s.prosthesis_in_stance(true);
  s.request_id(7);
  ok &= WriteSample(out / "topic_SensorState", "tracking", s);
  s.request_id(0);
  s.prosthesis_in_stance(false);
  ok &= WriteSample(out / "topic_SensorState", "nominal", s);

  StumbleEvent e;
  e.trial_id(1);
  e.request_id(7);
  e.q0_rad(q);
  e.qd0_rad_s(qd);
  e.step_length_index(5);
  e.onset_time_s(1.0);
  e.truth_kh_lo(0.4);
  e.truth_kh_hi(0.5);
  e.truth_kh(0.45);
  ok &= WriteSample(out / "topic_StumbleEvent", "event", e);
  e.step_length_index(-1);
  e.truth_kh(0.9);
  ok &= WriteSample(out / "topic_StumbleEvent", "bad_step", e);

  TrialOutcome o;
  o.trial_id(1);
  o.success(true);
  o.reason("converged to the nominal gait");
  o.steps(4);
  ok &= WriteSample(out / "topic_TrialOutcome", "success", o);

  HumanPrediction p;
  p.request_id(7);
  p.trial_id(1);
  p.kh_lo(0.4);
  p.kh_hi(0.5);
  p.predictor("oracle");
  ok &= WriteSample(out / "topic_HumanPrediction", "oracle", p);
  p.kh_lo(0.7);
  p.predictor("noisy");
  ok &= WriteSample(out / "topic_HumanPrediction", "reversed", p);

  PlanRequest r;
  r.request_id(7);
  r.trial_id(4);
  r.q0_rad(q);
  r.step_length_index(5);
  r.kh_lo(0.4);
  r.kh_hi(0.5);
  r.cost(COST_ZERO);
  r.preferred_kp(0.5);
  r.deadline_s(0.075);
  r.solver(SOLVER_EXACT);
  ok &= WriteSample(out / "topic_PlanRequest", "exact", r);
  r.cost(COST_PREFERRED);
  r.solver(SOLVER_IPOPT);
  ok &= WriteSample(out / "topic_PlanRequest", "ipopt", r);

  PlanResult w;
  w.request_id(1);
  w.worker_id(4);
  w.kp_lo(0.4);
  w.kp_hi(0.5);
  w.status(PLAN_FEASIBLE);
  w.solver(SOLVER_EXACT);
  w.kp_star(0.45);
  w.cost(0.0);
  w.margin_m(0.01);
  Interval interval;
  interval.lo(0.41);
  interval.hi(0.49);
  w.feasible().push_back(interval);
  w.detail("");
  ok &= WriteSample(out / "topic_PlanResult", "feasible", w);
  w.status(PLAN_INFEASIBLE);
  w.feasible().clear();
  w.detail("X_R leaves X_T");
  ok &= WriteSample(out / "topic_PlanResult", "infeasible", w);

  KneeCommand c;
  c.request_id(9);
  c.trial_id(1);
  c.mode(KNEE_RECOVERY);
  c.kp_star(0.5);
  c.step_length_index(5);
  c.kh_model(0.45);
  c.valid_from_tick(0);
  c.valid_until_tick(std::numeric_limits<std::uint64_t>::max());
  c.kp_subinterval(5);
  c.margin_m(0.01);
  ok &= WriteSample(out / "topic_KneeCommand", "recovery", c);
  c.mode(KNEE_FALLBACK);
  c.reason("no feasible subproblem");
  ok &= WriteSample(out / "topic_KneeCommand", "fallback", c);

  KneeTorque t;
  t.tick(3);
  t.trial_id(1);
  t.torque_nm(-12.5);
  t.saturated(false);
  t.applied_request_id(2);
  t.source(TORQUE_RECOVERY);
  ok &= WriteSample(out / "topic_KneeTorque", "torque", t);

  Health h;
  h.service("planner_worker");
  h.instance("worker_3");
  h.state(HEALTH_OK);
  h.message("ready");
  h.heartbeats(10);
  h.errors(0);
  h.t_s(1.7e9);
  ok &= WriteSample(out / "topic_Health", "ok", h);
  return ok;
}

bool WriteRecordings(const fs::path& dir) {
  fs::create_directories(dir);
  mcap::WriterOptions zstd;
  zstd.chunk_size = 512;
  mcap::WriterOptions raw = zstd;
  raw.compress = false;
  mcap::WriterOptions no_summary = raw;
  no_summary.write_summary = false;
  const struct {
    const char* file;
    mcap::WriterOptions options;
    int messages;
  } kFiles[] = {{"zstd.mcap", zstd, 12},
                {"raw.mcap", raw, 12},
                {"no_summary.mcap", no_summary, 6},
                {"no_messages.mcap", zstd, 0}};
  for (const auto& f : kFiles) {
    if (auto ok = mcap::testing::WriteSample(dir / f.file, f.options, f.messages, 7); !ok) {
      std::fprintf(stderr, "fuzz_seeds: %s\n", ok.error().message.c_str());
      return false;
    }
  }
  // lz4 chunks and an attachment for the reader; the lz4 target's own inputs (4 bytes of
  // declared size, then a frame); the merge target's (its choice bytes).
  mcap::WriterOptions lz4 = zstd;
  lz4.compression = "lz4";
  if (auto ok = mcap::testing::WriteSample(dir / "lz4.mcap", lz4, 12, 7); !ok) {
    std::fprintf(stderr, "fuzz_seeds: %s\n", ok.error().message.c_str());
    return false;
  }
  const fs::path lz4_dir = dir.parent_path() / "mcap_lz4";
  fs::create_directories(lz4_dir);
  const std::string text = "lz4 seed: a few repeated words, repeated words, repeated words";
  std::vector<std::uint8_t> frame;
  if (!mcap::internal::CompressLz4(
          mcap::internal::Bytes(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
          &frame))
    return false;
  std::vector<std::uint8_t> seed = {static_cast<std::uint8_t>(text.size()), 0, 0, 0};
  seed.insert(seed.end(), frame.begin(), frame.end());
  std::ofstream(lz4_dir / "frame.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(seed.data()), static_cast<std::streamsize>(seed.size()));
  const fs::path merge_dir = dir.parent_path() / "mcap_summary_merge";
  fs::create_directories(merge_dir);
  // channels, messages, compression, extras (chunk size, metadata 0x10, attachment 0x20), kept
  // schemas, kept channels, statistics; then the messages' channel bytes.
  const std::vector<std::vector<std::uint8_t>> choices = {
      {3, 16, 2, 0x30, 5, 2, 1, 1, 2, 3, 4, 5, 6, 7, 8, 9},
      {1, 8, 0, 0, 0, 0, 0, 7, 7, 7},
      {2, 32, 1, 0x21, 0xff, 0xff, 1, 1, 2, 1, 2, 1, 2, 1, 2, 1, 2},
  };
  int i = 0;
  for (const std::vector<std::uint8_t>& c : choices) {
    std::ofstream(merge_dir / ("choice" + std::to_string(i++)), std::ios::binary)
        .write(reinterpret_cast<const char*>(c.data()), static_cast<std::streamsize>(c.size()));
  }
  return true;
}

}  // namespace
}  // namespace triprtd::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out = argv[1];
  if (!triprtd::fuzz::WriteRecordings(out / "mcap_reader") || !triprtd::fuzz::WriteTopics(out)) {
    std::fprintf(stderr, "fuzz_seeds: could not write the seeds under %s\n", out.c_str());
    return 1;
  }
  return 0;
}
