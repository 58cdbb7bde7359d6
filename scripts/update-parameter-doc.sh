#!/usr/bin/env bash
# Rewrite doc/parameters.prm from `vofdem --print-parameters` (a test checks it is current).
set -euo pipefail
cd "$(dirname "$0")/.."
build/vofdem --print-parameters > doc/parameters.prm
echo "wrote doc/parameters.prm"
