// libFuzzer entry point for the readers of the offline bundle's files (one target per file kind,
// chosen by TRIPRTD_FUZZ_BUNDLE): manifest.json, fits.json, stumbles.json, targetsets.json,
// gaits.json and reach.json. Any bytes must give an error naming file and field, or data that
// passed the reader's checks; never a crash, hang or uncaught exception. The readers take a
// path, so the input goes through a scratch file. Seeds: tests/fixtures/fuzz/<kind>.json.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/reach/reach_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = triprtd::fuzz;
#if TRIPRTD_FUZZ_BUNDLE == 1
  (void)fuzz::WriteInput(data, size, triprtd::bundle::kManifestName);
  auto manifest = triprtd::bundle::ReadManifest(fuzz::ScratchDir());
  // The service checks fixed names against it (the files are absent here: an error each).
  if (manifest) (void)triprtd::bundle::VerifyFile(fuzz::ScratchDir(), *manifest, "fits.json", 1);
#elif TRIPRTD_FUZZ_BUNDLE == 2
  std::string inputs_hash;
  (void)triprtd::stumble::LoadFits(fuzz::WriteInput(data, size, "fits.json"), &inputs_hash);
#elif TRIPRTD_FUZZ_BUNDLE == 3
  std::string inputs_hash;
  (void)triprtd::stumble::LoadRecoveries(fuzz::WriteInput(data, size, "stumbles.json"),
                                         &inputs_hash);
#elif TRIPRTD_FUZZ_BUNDLE == 4
  (void)triprtd::targetset::LoadTargetSets(fuzz::WriteInput(data, size, "targetsets.json"));
#elif TRIPRTD_FUZZ_BUNDLE == 5
  (void)triprtd::gait::LoadGaitLibrary(fuzz::WriteInput(data, size, "gaits.json"));
#elif TRIPRTD_FUZZ_BUNDLE == 6
  (void)triprtd::reach::LoadReachTable(fuzz::WriteInput(data, size, "reach.json"));
#else
#error "TRIPRTD_FUZZ_BUNDLE must name a file kind (1..6)"
#endif
  return 0;
}
