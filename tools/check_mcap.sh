#!/usr/bin/env bash
# Independent check of MCAP logs with Foxglove's Python reader: creates tools/.venv (once),
# installs tools/requirements.txt, and runs tools/check_mcap.py on each file given.
# Usage: tools/check_mcap.sh [--expect-status ok|failed|interrupted|any] LOG.mcap [LOG2.mcap ...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
# pip is quiet and fast when the pinned versions are already there.
"$venv/bin/pip" install -q --disable-pip-version-check -r "$here/requirements.txt"
opts=()
files=()
while [ $# -gt 0 ]; do
    case "$1" in
        --expect-status|--validate-every) opts+=("$1" "$2"); shift 2 ;;
        *) files+=("$1"); shift ;;
    esac
done
if [ ${#files[@]} -eq 0 ]; then
    echo "usage: $0 [--expect-status ok|failed|interrupted|any] LOG.mcap [...]" >&2
    exit 2
fi
status=0
for f in "${files[@]}"; do
    "$venv/bin/python" "$here/check_mcap.py" "${opts[@]}" "$f" || status=1
done
exit $status
