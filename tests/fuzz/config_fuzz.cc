// libFuzzer entry point for the YAML config loaders (one target per loader, chosen by
// TRIPRTD_FUZZ_CONFIG): any text must give an error naming file and key, or a config that
// passed its checks; never a crash, hang or uncaught exception. The loaders take a path, so the
// input goes through a scratch file. Seeds: deploy/config, deploy/system and tests/fixtures.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

#if TRIPRTD_FUZZ_CONFIG == 1
#include "triprtd/config/offline_config.h"
#elif TRIPRTD_FUZZ_CONFIG == 2
#include "simulate_config.h"
#elif TRIPRTD_FUZZ_CONFIG == 3
#include "system_config.h"
#elif TRIPRTD_FUZZ_CONFIG == 4
#include "triprtd/config/biped_params.h"
#else
#error "TRIPRTD_FUZZ_CONFIG must name a loader (1..4)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = triprtd::fuzz::WriteInput(data, size, "config.yaml");
#if TRIPRTD_FUZZ_CONFIG == 1
  (void)triprtd::config::LoadOfflineConfig(file);
#elif TRIPRTD_FUZZ_CONFIG == 2
  (void)triprtd::simulate::LoadSimulateConfig(file);
#elif TRIPRTD_FUZZ_CONFIG == 3
  // No binary directories: binaries resolve through $PATH or fail, which is what is checked.
  (void)triprtd::launch::LoadSystemConfig(file, triprtd::launch::LoadOptions{});
#elif TRIPRTD_FUZZ_CONFIG == 4
  (void)triprtd::config::LoadBipedParams(file, "rabbit");
#endif
  return 0;
}
