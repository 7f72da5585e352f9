#!/bin/sh
# One translation unit through clang-tidy for tidy_test.sh: TIDY BUILD UNIT OUT TIMEOUT_S.
# Writes OUT/<unit>.log; records in OUT/failed_units a unit that was not checked to the end.
# clang-tidy 16 has been seen to hang (22 min on a unit that takes 17 s) and to crash (SIGSEGV
# in bugprone-unchecked-optional-access's dataflow on services/simulator/deployment_report.cc,
# with a stack dump naming that check): a hang or a crash is retried once; a unit that crashes
# twice is checked again without that one check and listed in OUT/degraded_units, so every
# other check still covers it and the report says which unit missed which check.
tidy=$1 build=$2 unit=$3 out=$4 limit=$5
log="$out/$(echo "$unit" | tr / _).log"
run() {
  timeout "$limit" "$tidy" -p "$build" --quiet --extra-arg=-std=c++2b \
    --extra-arg=-D__cpp_concepts=202002L --extra-arg=-Wno-macro-redefined "$@" "$unit" >"$log" 2>&1
}
run; rc=$?
if [ "$rc" -eq 124 ] || [ "$rc" -gt 128 ]; then
  echo "$unit: exit $rc, retried" >>"$out/retried_units"
  run; rc=$?
fi
if [ "$rc" -gt 128 ] && grep -q "Processing 'bugprone-unchecked-optional-access'" "$log"; then
  cp "$log" "$log.crash"
  echo "$unit: clang-tidy crashed twice in bugprone-unchecked-optional-access; checked without it" \
    >>"$out/degraded_units"
  run --checks=-bugprone-unchecked-optional-access; rc=$?
fi
if [ "$rc" -ne 0 ]; then
  reason=""
  [ "$rc" -eq 124 ] && reason=" (over $limit s)"
  echo "$unit: clang-tidy exit $rc$reason" >>"$out/failed_units"
fi
exit 0
