# Replay a recording into the recorder: triprtd_replay as the driver publishes every recorded
# payload as fast as possible (reliable, keep all: nothing is overwritten), the recorder records
# what arrives. The two recordings then have the same payloads per topic
# (`triprtd_replay compare IN OUT --topics '(?!Health).*'`; Health differs: the recorder's own).
#   TRIPRTD_REPLAY_IN=out/recordings/experiment.mcap triprtd_launch deploy/system/replay_roundtrip.yaml
domain: 19
profiles: deploy/dds/profiles.xml
profile: loopback_udp
bundle: out/bundle
config: deploy/config/offline.yaml
services:
  - name: recorder
    binary: triprtd_recorder
    args: [--out, "${TRIPRTD_REPLAY_OUT:-out/recordings/replayed.mcap}", --overwrite,
           --stats-file, "${TRIPRTD_REPLAY_OUT:-out/recordings/replayed.mcap}.json"]
driver:
  name: replay
  binary: ${TRIPRTD_BUILD:-build}/tools/replay/triprtd_replay
  bundle_flags: false
  args: [play, "${TRIPRTD_REPLAY_IN:-out/recordings/experiment.mcap}", --fast, --wait-for-readers, "1",
         --ack-timeout, "120"]
