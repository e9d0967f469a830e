#!/usr/bin/env bash
# The README's two commands:  bash cmake/quickstart.sh bench  |  bash cmake/quickstart.sh test
# A fresh Debian 12 machine may not even have `make`: install it first, then hand over to the
# Makefile, whose targets install every other missing package (cmake/install-deps.sh).
set -euo pipefail
target=${1:-}
case "$target" in
  bench | test) ;;
  *) echo "usage: bash cmake/quickstart.sh bench|test" >&2; exit 2 ;;
esac
if ! command -v make >/dev/null 2>&1; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "quickstart: installing make" >&2
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends make
fi
exec make -C "$(dirname "$0")/.." "$target"
