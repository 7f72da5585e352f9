#!/usr/bin/env bash
# Installs the Debian 12 packages TRIP-RTD needs, and only those that are missing.
# Idempotent: a second run with everything present touches nothing and needs no network.
# Used by the README's quick-start commands and by .ci/run.
set -euo pipefail

# One package per line; grouped by what needs it. Add to the list, never install by hand.
packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # numerics and configuration
  libeigen3-dev libboost-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # nonlinear programming (gait optimisation): Ipopt 3.11.9 with MUMPS
  coinor-libipopt-dev
  # computational geometry (target-set convex hulls), header-only: keep it in small TUs
  libcgal-dev
  # artifact bundle checksums (SHA-256 from OpenSSL's libcrypto)
  libssl-dev
  # MCAP recordings (libs/mcap): zstd and lz4 chunk compression, zlib's CRC-32
  libzstd-dev liblz4-dev zlib1g-dev
  # tests and benchmarks (lz4, zstd: the MCAP layout-variant test compresses chunks with them)
  libgtest-dev libgmock-dev libbenchmark-dev lz4 zstd
  # plots (stick figures, animations)
  gnuplot-nox
  # report.html (tools/experiment/report_html.sh: Markdown and figures into one page), and its
  # test, which renders the page in headless Chromium and checks the screenshot's format (file)
  pandoc chromium file
  # DDS (online system): Fast DDS 2.9.1, Fast CDR, the IDL code generator (Java) and the
  # `fastdds` CLI (shm clean, discovery server); only transport, services and their tests use it
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # launcher tests: the status JSON (jq), network namespaces and sockets (iproute2: ip, ss)
  jq iproute2
  # readiness: services say READY=1 with sd_notify (the launcher and systemd listen)
  libsystemd-dev
  # fuzzing (tools/fuzz.sh, ctest fuzz.smoke): clang 16 with libFuzzer and the sanitizer
  # runtimes; Debian 12's default clang 14 cannot compile libstdc++ 12's <expected>
  clang-16 libclang-rt-16-dev libfuzzer-16-dev
  # lint gates (ctest -L lint): the formatter and the static checks, pinned to one version
  clang-format-16 clang-tidy-16
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
else
  echo "install_deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The MCAP conformance checker (tools/mcap_check: the reference @mcap/core reader, pinned by
# its package-lock.json). Optional: without node/npm its ctest test is skipped. Only installed
# when node_modules is absent, so a second run needs no network.
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mcap_check="${repo_root}/tools/mcap_check"
if [ -d "${mcap_check}/node_modules" ]; then
  echo "install_deps: tools/mcap_check/node_modules present"
elif command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1; then
  echo "install_deps: npm ci --prefix tools/mcap_check"
  npm ci --prefix "${mcap_check}" --no-audit --no-fund
else
  echo "install_deps: node/npm not found; skipping tools/mcap_check (its test will be skipped)"
fi
echo "install_deps: done"
