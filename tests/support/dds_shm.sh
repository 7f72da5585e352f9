# Sourced by the system tests: Fast DDS's /dev/shm files (segments and semaphores; other
# programs' files are not a run's). shm_list prints them sorted; shm_leaked BEFORE prints those
# new since the list in file BEFORE that are still there after up to 5 s — a DDS test running
# beside this one (ctest -j 2) may hold a segment for a moment, a leak of this run's stays.
shm_list() { ls /dev/shm | sed -n "/fastrtps/p" | sort; }
shm_leaked() {
  local before="$1" left=""
  for _ in $(seq 1 25); do
    left=$(comm -13 "$before" <(shm_list) || true)
    [ -z "$left" ] && return 0
    sleep 0.2
  done
  echo "$left"
}
