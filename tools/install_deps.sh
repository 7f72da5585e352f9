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
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots (stick figures, animations)
  gnuplot-nox
  # DDS (online system): Fast DDS 2.9.1, Fast CDR, the IDL code generator (Java) and the
  # `fastdds` CLI (shm clean, discovery server); only transport, services and their tests use it
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # launcher tests: the status JSON (jq), network namespaces and sockets (iproute2: ip, ss)
  jq iproute2
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
