# Sourced by CLI tests (needs $work and fail()): expect_refusal BINARY TEXT ARGS... runs the
# binary and requires a refusal to start: exit 2, exactly one line on stderr, starting with the
# binary's name and containing TEXT.
expect_refusal() {
  local bin="$1" want="$2"
  shift 2
  local rc=0
  "$bin" "$@" >"$work/out" 2>"$work/err" || rc=$?
  [[ $rc -eq 2 ]] || fail "$(basename "$bin") $* exited $rc, expected 2: $(cat "$work/err")"
  [[ $(wc -l <"$work/err") -eq 1 ]] || fail "$(basename "$bin") $*: expected one line on stderr, got: $(cat "$work/err")"
  grep -q "^$(basename "$bin"): " "$work/err" || fail "$(basename "$bin") $*: line does not start with the binary's name"
  grep -qF -- "$want" "$work/err" || fail "$(basename "$bin") $*: '$want' not in: $(cat "$work/err")"
}
