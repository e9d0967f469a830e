#!/usr/bin/env bash
# Installs the Debian 12 packages kdpack's build, tests, benchmarks and tools need, skipping
# what is already there. Safe to run repeatedly; needs root (or sudo) only when something is
# missing.
#   install-deps.sh            the core list below (make test, make bench, make sanitize)
#   install-deps.sh fuzz lint  also the optional groups: fuzz = clang + libFuzzer runtime
#                              (make fuzz), lint = clang-tidy (make lint), clang = clang-14
#                              (make vectorization-check). They stay out of the core list: a
#                              plain build never needs them.
set -euo pipefail

packages=(
  cmake make g++ binutils pkg-config
  libxsimd-dev xtl-dev libtbb-dev    # core library (Debian's xsimd target needs xtl)
  libgtest-dev libbenchmark-dev      # tests, micro-benchmarks
  libembree-dev                      # the baseline the benchmarks and tests compare against
  libassimp-dev zlib1g-dev           # mesh loaders
  libstb-dev libcxxopts-dev          # PNG output, command-line flags (tools)
  python3 python3-matplotlib         # benchmark plots
  valgrind                           # the instruction-count guard (tests/vectorization)
)
for group in "$@"; do
  case "$group" in
    fuzz) packages+=(clang-14 libclang-rt-14-dev) ;; # libFuzzer + ASan/UBSan runtimes for clang
    lint) packages+=(clang-tidy-14) ;;               # clang-tidy-14 and run-clang-tidy-14
    clang) packages+=(clang-14) ;;                   # a second compiler for the guard
    *) echo "install-deps: unknown group '$group' (known: fuzz lint clang)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
