# Sourced by the CLI end-to-end tests: strict mode, the binary under test ($bin), the source
# root ($src), a scratch folder removed on exit ($work), and fail().
set -euo pipefail
bin="$1"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
