#!/usr/bin/env bash
# Installs the Debian packages the project needs. The one place that names packages.
# Idempotent: quiet and fast when everything is already installed. Run as root on Debian 12.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git ccache
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  libeigen3-dev
  liboctomap-dev octomap-tools
  libhdf5-dev hdf5-tools
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libpng-dev zlib1g-dev
  libnanoflann-dev
  cyclonedds-dev cyclonedds-tools
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang libclang-rt-14-dev
  iproute2 util-linux procps
  openssl
  ffmpeg
  python3
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "bootstrap: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi

echo "bootstrap: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "bootstrap: done"
