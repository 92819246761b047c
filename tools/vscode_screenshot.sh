#!/usr/bin/env bash
# Retake docs/img/vscode.png: VS Code (code-server in headless Chromium) with the extension
# built from editors/vscode and `etrobo-dsl lsp`, on a copy of examples/01_line_trace.etr
# with two planted mistakes (a misspelt profile, a distance without its unit).
#
# Usage: tools/vscode_screenshot.sh [OUT.png]          (default: docs/img/vscode.png)
# Needs node/npm, Chromium (CHROMIUM=..., default: chromium on PATH) and `etrobo-dsl` with
# the [lsp] extra (ETROBO_DSL=..., default: etrobo-dsl on PATH). The first run downloads
# code-server and playwright-core with npm into VSCODE_SHOT_DIR (default:
# ${TMPDIR:-/tmp}/etrobo-dsl-vscode-shot). code-server listens on 127.0.0.1 only.
# Not part of the test suite (it downloads and takes minutes).
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-$repo/docs/img/vscode.png}")
work=${VSCODE_SHOT_DIR:-${TMPDIR:-/tmp}/etrobo-dsl-vscode-shot}
port=${VSCODE_SHOT_PORT:-18437}
code_server_version=4.100.3
chromium=${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
server=${ETROBO_DSL:-$(command -v etrobo-dsl || true)}

die() { echo "vscode_screenshot.sh: $*" >&2; exit 2; }
[ -n "$chromium" ] && [ -x "$chromium" ] || die "no Chromium found; set CHROMIUM=/path/to/chromium"
[ -n "$server" ] && [ -x "$server" ] || die "no etrobo-dsl found; pip install -e '.[lsp]' or set ETROBO_DSL"
server=$(realpath "$server")
# stdin closed: a working server exits 0 at once; without the [lsp] extra it says why
timeout 60 "$server" lsp </dev/null >/dev/null \
  || die "'$server lsp' cannot run (pip install -e '.[lsp]')"
command -v npm >/dev/null || die "npm is missing"
mkdir -p "$work"

# 1. code-server and playwright-core, once
if [ ! -x "$work/node_modules/.bin/code-server" ] || [ ! -d "$work/node_modules/playwright-core" ]; then
  echo "installing code-server $code_server_version and playwright-core into $work"
  npm install --prefix "$work" --no-audit --no-fund \
    "code-server@$code_server_version" playwright-core
fi
code_server=$work/node_modules/.bin/code-server
# its own config (without one, code-server writes ~/.config/code-server/config.yaml)
printf 'bind-addr: 127.0.0.1:%s\nauth: none\ncert: false\n' "$port" > "$work/config.yaml"

# 2. the extension as it is in this checkout
vsix=$work/etrobo-dsl.vsix
(
  cd "$repo/editors/vscode"
  [ -d node_modules ] || npm ci --no-audit --no-fund
  bash scripts/package.sh "$vsix"
)
"$code_server" --config "$work/config.yaml" --extensions-dir "$work/ext" \
  --user-data-dir "$work/ud" --install-extension "$vsix" --force

# 3. the workspace: the planted copy, the server command, a quiet editor
demo=$work/demo
rm -rf "$demo"
mkdir -p "$demo/.vscode" "$work/ud/User"
sed -e 's/profile=steady)/profile=stedy)/' -e 's/>= 6100 mm$/>= 6100/' \
  "$repo/examples/01_line_trace.etr" > "$demo/01_line_trace.etr"
grep -q 'profile=stedy)' "$demo/01_line_trace.etr" && grep -q '>= 6100$' "$demo/01_line_trace.etr" \
  || die "examples/01_line_trace.etr changed; update the planted mistakes in this script"
python3 - "$server" "$demo/.vscode/settings.json" "$work/ud/User/settings.json" <<'PY'
import json, sys
server, workspace, user = sys.argv[1:]
with open(workspace, "w") as f:
    json.dump({"etroboDsl.server.path": server}, f, indent=2)
with open(user, "w") as f:
    json.dump({
        "workbench.startupEditor": "none",
        "workbench.tips.enabled": False,
        "security.workspace.trust.enabled": False,
        "telemetry.telemetryLevel": "off",
        "extensions.ignoreRecommendations": True,
        "update.mode": "none",
        "editor.minimap.enabled": False,
        "editor.scrollBeyondLastLine": False,
        "remote.autoForwardPorts": False,
    }, f, indent=2)
PY
echo "etrobo-dsl lint of the file in the picture:"
(cd "$demo" && "$server" lint 01_line_trace.etr) || true

# 4. code-server on loopback, the picture, code-server stopped
"$code_server" --config "$work/config.yaml" --user-data-dir "$work/ud" \
  --extensions-dir "$work/ext" --disable-telemetry --disable-update-check \
  --disable-workspace-trust "$demo" > "$work/code-server.log" 2>&1 &
cs_pid=$!
trap 'kill "$cs_pid" 2>/dev/null || true; wait "$cs_pid" 2>/dev/null || true' EXIT
for i in $(seq 60); do
  curl -fsS -o /dev/null "http://127.0.0.1:$port/healthz" 2>/dev/null && break
  kill -0 "$cs_pid" 2>/dev/null || die "code-server exited; see $work/code-server.log"
  [ "$i" -lt 60 ] || die "code-server did not answer on 127.0.0.1:$port in 60 s"
  sleep 1
done
shot=$work/shot.png
echo "Problems panel:"
CHROMIUM=$chromium NODE_PATH=$work/node_modules \
  node "$repo/tools/vscode_screenshot.js" "http://127.0.0.1:$port/?folder=$demo" \
  01_line_trace.etr line_trace "$shot"
mkdir -p "$(dirname "$out")"
cp "$shot" "$out.tmp.$$" && mv -f "$out.tmp.$$" "$out"
echo "wrote $out ($(stat -c %s "$out") bytes)"
