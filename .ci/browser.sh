#!/usr/bin/env bash
# CI stage: install headless Chromium (Debian's `chromium`) so that the browser test of the HTML
# report (tests/reports/pages/html_report_test.cc) runs instead of skipping. Runs before the test suite.
set -euo pipefail
if command -v chromium > /dev/null 2>&1; then
  echo "browser: $(chromium --version 2>/dev/null || echo chromium) already installed"
  exit 0
fi
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
export DEBIAN_FRONTEND=noninteractive
as_root apt-get update -qq
as_root apt-get install -y -qq --no-install-recommends chromium > /dev/null
echo "browser: installed $(chromium --version 2>/dev/null || echo chromium)"
