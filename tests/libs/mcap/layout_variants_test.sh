#!/usr/bin/env bash
# Conformance of the reader with files it did not write (issue 24): every record-layout variant
# the spec allows, written by the reference writer (@mcap/core, tools/mcap_check/
# make_variants.mjs; chunks compressed by the Debian lz4/zstd tools), must give exactly the
# schemas, channels (with their schemas and message counts), metadata and attachments that were
# written, in `triprtd_replay info --json`, with and without --check (every message read, CRCs
# checked); `attachments --extract` gives back the attachments' bytes.
#   layout_variants_test.sh TRIPRTD_REPLAY CHECKER_DIR OUT_DIR
# Exits 77 (ctest SKIP_RETURN_CODE) only when node, the checker's node_modules, lz4 or zstd is
# missing.
set -euo pipefail
replay=$1
checker_dir=$2
out=$3
for t in node lz4 zstd jq; do
  command -v "$t" >/dev/null 2>&1 || { echo "SKIP: $t is not installed (tools/install_deps.sh)"; exit 77; }
done
[ -d "$checker_dir/node_modules/@mcap/core" ] || { echo "SKIP: $checker_dir/node_modules is missing (npm ci --prefix tools/mcap_check)"; exit 77; }
rm -rf "$out"
mkdir -p "$out"
node "$checker_dir/make_variants.mjs" "$out"
fail=0
for file in "$out"/*.mcap; do
  name=$(basename "$file")
  for check in "" --check; do
    got=$("$replay" info --json $check "$file" | jq -cS '.[0] | {messages, schemas, channels: [.channels[] | {topic, type, encoding, messages, metadata}], metadata, attachments: [.attachments[] | del(.offset)], compression}')
    want=$(jq -cS --arg f "$name" '.[$f]' "$out/expected.json")
    if [ "$got" != "$want" ]; then
      echo "FAIL: $name${check:+ ($check)}:"
      echo "  want $want"
      echo "  got  $got"
      fail=1
    fi
  done
  rm -rf "$out/extract" && mkdir -p "$out/extract"
  "$replay" attachments "$file" --extract "$out/extract" >/dev/null
  [ "$(cat "$out/extract/config.yaml")" = "seed: 2" ] && [ -f "$out/extract/empty.bin" ] && [ ! -s "$out/extract/empty.bin" ] \
    || { echo "FAIL: $name: attachments --extract"; fail=1; }
  [ "$fail" -ne 0 ] || echo "ok: $name ($(jq -r --arg f "$name" '.[$f].compression | if . == "" then "uncompressed" else . end' "$out/expected.json"))"
done
[ "$fail" -eq 0 ] || exit 1
echo "PASS: $(ls "$out"/*.mcap | wc -l) layout variants read as written"
