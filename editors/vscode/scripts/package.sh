#!/usr/bin/env bash
# Build the extension and package it as a .vsix (no network: run `npm ci` first).
# Usage: scripts/package.sh [OUT.vsix]   (default: etrobo-dsl-VERSION.vsix here)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -d node_modules ]; then
  echo "package.sh: node_modules is missing; run 'npm ci' in editors/vscode first" >&2
  exit 2
fi
npm run --silent compile
args=(package --skip-license --allow-missing-repository)
if [ $# -ge 1 ]; then
  args+=(--out "$1")
fi
exec npx --no-install vsce "${args[@]}"
