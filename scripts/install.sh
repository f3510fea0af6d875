#!/usr/bin/env bash
# Install va2pddl and its test tools into the current Python, and a Java runtime for ENHSP
# where `java` is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v java >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq default-jre-headless >/dev/null
fi
python3 -m pip install -q --disable-pip-version-check -e '.[test]'
# pyenv only sees a new console script after a rehash
if command -v pyenv >/dev/null 2>&1; then pyenv rehash; fi
