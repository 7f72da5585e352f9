#include "stage_support.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <thread>

#include "triprtd/biped/params.h"
#include "triprtd/common/file_io.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/stumble/stumble_io.h"

namespace triprtd::offline {
namespace {

Result<Inputs> OpenInputs(const OfflineConfig& config, const StageOptions& options,
                          const std::vector<std::pair<std::string, int>>& files,
                          const std::string& stage, const std::vector<std::string>& sections) {
  Inputs in;
  Result<bundle::Manifest> manifest = bundle::ReadManifest(options.bundle_dir);
  if (!manifest) {
    return Fail(manifest.error().message + " (run the earlier stages first)");
  }
  in.manifest = *manifest;
  // The program itself is an input: a rebuilt triprtd_offline may compute different results,
  // so its checksum is part of the hash and a code change makes the stage run again.
  Result<std::string> program = bundle::Sha256OfFile("/proc/self/exe");
  if (!program) return std::unexpected(program.error());
  std::string all = stage + "\n" + *program;
  for (const std::string& section : sections) all += "\n" + config.section_text.at(section);
  for (const auto& [name, version] : files) {
    if (Result<void> ok = bundle::VerifyFile(options.bundle_dir, in.manifest, name, version); !ok) {
      return Fail(ok.error().message);
    }
    all += "\n" + name + " " + in.manifest.files.at(name).sha256;
  }
  in.hash = bundle::Sha256Hex(all);
  Result<biped::BipedParams> params =
      config::LoadBipedParams(config.params_file, config.parameter_set);
  if (!params) return std::unexpected(params.error());
  in.model = std::make_unique<biped::BipedModel>(*params);
  return in;
}

bool UpToDate(const StageOptions& options, const Inputs& in, const std::string& name, int version) {
  if (options.force) return false;
  if (!bundle::VerifyFile(options.bundle_dir, in.manifest, name, version)) return false;
  Result<std::string> hash = stumble::ReadInputsHash(options.bundle_dir / name);
  return hash && *hash == in.hash;
}

}  // namespace

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::optional<int> BeginStage(const char* stage, const OfflineConfig& config,
                              const StageOptions& options, const std::vector<std::string>& sections,
                              const std::vector<std::pair<std::string, int>>& files,
                              const std::string& output, int output_version, Inputs* in) {
  Result<Inputs> opened = OpenInputs(config, options, files, stage, sections);
  if (!opened) {
    std::fprintf(stderr, "triprtd_offline: %s: %s\n", stage, opened.error().message.c_str());
    return 2;
  }
  *in = std::move(*opened);
  if (UpToDate(options, *in, output, output_version)) {
    std::printf("%s: %s is up to date (use --force to rebuild)\n", stage,
                (options.bundle_dir / output).c_str());
    return 0;
  }
  return std::nullopt;
}

int Record(const StageOptions& options, const std::string& name, int version) {
  Result<bundle::Manifest> manifest = bundle::ReadManifest(options.bundle_dir);
  if (!manifest) {
    std::fprintf(stderr, "triprtd_offline: %s\n", manifest.error().message.c_str());
    return 1;
  }
  if (Result<void> added = bundle::AddFile(options.bundle_dir, name, version, &*manifest);
      !added || !bundle::WriteManifest(options.bundle_dir, *manifest)) {
    std::fprintf(stderr, "triprtd_offline: cannot update the bundle manifest\n");
    return 1;
  }
  return 0;
}

int WriteReportFile(const std::filesystem::path& file, const std::string& text) {
  if (Result<void> wrote = WriteFileAtomically(file, text); !wrote) {
    std::fprintf(stderr, "triprtd_offline: %s\n", wrote.error().message.c_str());
    return 1;
  }
  return 0;
}

// Simulations are independent and nothing here touches Ipopt, so threads are safe.
void ParallelFor(int n, const std::function<void(int)>& work) {
  const int threads = std::max(1, std::min<int>(n, std::thread::hardware_concurrency()));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) work(i);
    });
  }
  for (std::thread& th : pool) th.join();
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace triprtd::offline
