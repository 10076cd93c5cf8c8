#!/usr/bin/env bash
# Renders every preset into docs/gallery/NAME.png and writes docs/gallery.md with each
# preset's parameters and its GPU time per pass (median of RUNS renders, default 3).
# Usage: scripts/gallery.sh            (lavapipe unless VK_ICD_FILENAMES says otherwise)
#        RUNS=5 scripts/gallery.sh
set -euo pipefail
cd "$(dirname "$0")/.."
lvp=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [[ -z "${VK_ICD_FILENAMES:-}" && -f "$lvp" ]]; then
    export VK_ICD_FILENAMES="$lvp"
fi
runs="${RUNS:-3}"
cargo build --release --quiet
bin=target/release/miga
out=docs/gallery
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" presets > "$tmp/presets.txt"
for name in $(awk '{print $1}' "$tmp/presets.txt"); do
    "$bin" presets --toml "$name" > "$tmp/$name.toml"
    for run in $(seq "$runs"); do
        "$bin" render --preset "$name" -o "$out/$name.png" --json \
            > "$tmp/$name.$run.json" 2> "$tmp/$name.$run.log"
    done
    echo "rendered $name"
done
commit=$(git rev-parse --short HEAD)
[[ -z "$(git status --porcelain --untracked-files=no)" ]] || commit="$commit (with uncommitted changes)"
python3 scripts/gallery_md.py "$tmp" "$runs" "$commit" > docs/gallery.md
echo "wrote docs/gallery.md"
