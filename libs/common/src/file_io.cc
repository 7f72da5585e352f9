#include "triprtd/common/file_io.h"

#include <fstream>
#include <system_error>

namespace triprtd {

Result<void> WriteFileAtomically(const std::filesystem::path& file, std::string_view text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Fail(tmp.string() + ": cannot write");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();  // flushes; a failed close is a failed write (a full disk shows up here)
    if (!out) return Fail(tmp.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return Fail(file.string() + ": cannot rename into place: " + ec.message());
  return {};
}

}  // namespace triprtd
