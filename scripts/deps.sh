#!/usr/bin/env bash
# Installs the Debian 12 packages capsule-pore builds and tests with (../shared/deps.md).
set -euo pipefail
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
  cmake g++ make pkg-config git \
  libeigen3-dev libspectra-dev libboost-math-dev libsundials-dev \
  libhdf5-dev hdf5-tools \
  libgtest-dev libgmock-dev libbenchmark-dev \
  gnuplot-nox slurm-wlm munge libhmat-oss-dev libopenblas-openmp-dev \
  libcli11-dev nlohmann-json3-dev libfmt-dev libtomlplusplus-dev libspdlog-dev >/dev/null
