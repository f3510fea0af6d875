#!/usr/bin/env bash
# Install va2pddl and its test tools into a virtual environment, .venv/ beside this
# checkout (a system Python that refuses `pip install`, PEP 668, is never touched), a Java
# runtime for ENHSP where `java` is missing, and Chromium for the tests of the HTML report. Then: `. .venv/bin/activate`.
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
apt_install() {
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$@" >/dev/null
}
if ! command -v java >/dev/null 2>&1; then
  apt_install default-jre-headless
fi
# the tests render the HTML report in a real headless browser
if ! command -v chromium >/dev/null 2>&1; then
  apt_install chromium
fi
# Debian's python3 has venv without ensurepip until python3-venv is installed
if ! "$python" -c "import ensurepip, venv" >/dev/null 2>&1; then
  apt_install python3-venv
fi
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -e '.[test]'
echo "installed into .venv; activate it with: . .venv/bin/activate"
