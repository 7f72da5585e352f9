# Sourced by the tests that start DDS participants: one allocator of domain ids for every test,
# bash and C++ alike (tests/support/dds_fixtures.h TestDomainId takes the same locks), so tests
# that ctest runs side by side never share a domain. An id is taken by holding an exclusive
# flock on $TRIPRTD_DOMAIN_LOCKS/ID.lock (default /tmp/triprtd_dds_domains) for as long as the
# test's shell — or a process it started — lives; a killed test frees its ids with its
# processes. Domain 0 is left to real deployments.
#
# triprtd_allocate_domains COUNT: sets $domain to the first of COUNT consecutive ids in
# 1..232 that no other test holds (the search starts at a pid-dependent id), or fails.
triprtd_allocate_domains() {
  local count=$1 dir=${TRIPRTD_DOMAIN_LOCKS:-/tmp/triprtd_dds_domains} tries start id fd
  local held=()
  mkdir -p "$dir"
  for ((tries = 0; tries < 232; ++tries)); do
    start=$(((($$ + tries) % (233 - count)) + 1))
    held=()
    for ((id = start; id < start + count; ++id)); do
      exec {fd}> "$dir/$id.lock"
      if ! flock -n "$fd"; then
        exec {fd}>&-
        break
      fi
      held+=("$fd")
    done
    if ((${#held[@]} == count)); then
      domain=$start
      return 0
    fi
    for fd in "${held[@]}"; do exec {fd}>&-; done
  done
  echo "FAIL: no $count consecutive free DDS domain ids in 1..232 (locks in $dir)" >&2
  return 1
}
