#!/usr/bin/env bash
# Regenerates miga's measurement pages from its own --json output:
#   docs/data/*.json   the raw output of every run, kept so the pages can be rebuilt and diffed
#   docs/error-vs-time.md, performance.md, paper.md, crumb-stats.md, ode.md (scripts/docs_md.py)
#   docs/sweep-*.{csv,png}, docs/ode-bench.png
# Each page is stamped with the device and the commit its numbers came from.
#
# Usage: scripts/docs.sh                 everything (about 25 minutes on lavapipe, 2 cores)
#        QUICK=1 scripts/docs.sh         skip the full-size sweep, profile and bench --paper
#        PAGES_ONLY=1 scripts/docs.sh    rebuild the pages from docs/data without running miga
# The device is lavapipe unless VK_ICD_FILENAMES says otherwise; the gallery has its own
# script (scripts/gallery.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
lvp=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [[ -z "${VK_ICD_FILENAMES:-}" && -f "$lvp" ]]; then
    export VK_ICD_FILENAMES="$lvp"
fi
if [[ -n "${PAGES_ONLY:-}" ]]; then
    python3 scripts/docs_md.py docs/data docs
    exit 0
fi
cargo build --release --quiet
bin=target/release/miga
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One run: `step NAME ARGS...` saves stdout (one JSON object) as $tmp/NAME.json.
step() {
    local name=$1
    shift
    echo "docs: $name: miga $*" >&2
    "$bin" "$@" --json > "$tmp/$name.json"
}

"$bin" render --width 8 --height 8 -o "$tmp/probe.png" --json > "$tmp/probe.json" 2> /dev/null
commit=$(git rev-parse --short HEAD)
[[ -z "$(git status --porcelain --untracked-files=no)" ]] || commit="$commit (with uncommitted changes)"
python3 - "$tmp" "$commit" <<'EOF'
import json, os, platform, sys, datetime
tmp, commit = sys.argv[1], sys.argv[2]
cpu = "unknown CPU"
for line in open("/proc/cpuinfo"):
    if line.startswith("model name"):
        cpu = line.split(":", 1)[1].strip()
        break
meta = {
    "device": json.load(open(f"{tmp}/probe.json"))["device"],
    "commit": commit,
    "date": datetime.date.today().isoformat(),
    "host": f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
}
json.dump(meta, open(f"{tmp}/meta.json", "w"), indent=1)
EOF

step sweep-quick sweep --quick --csv docs/sweep-quick.csv --plot docs/sweep-quick.png
step sweep-quick-pan1 sweep --quick --preset pan1 --csv docs/sweep-quick-pan1.csv \
    --plot docs/sweep-quick-pan1.png
step bench-default bench --compare --frames 3
step bench-lamp bench scenes/lamp.toml --compare --frames 3
step ode ode-bench --plot docs/ode-bench.png
if [[ -z "${QUICK:-}" ]]; then
    step sweep-full sweep --frames 1 --csv docs/sweep-full.csv --plot docs/sweep-full.png
    step profile profile --frames 2
    step paper bench --paper
fi

# The crumb: each scene's own volume grown (or computed), measured, with its peak memory.
crumbs=(default pan1 pan2 pan3 budin torta esponja)
for name in "${crumbs[@]}"; do
    scene=(--preset "$name")
    [[ $name == default ]] && scene=()
    echo "docs: crumb $name" >&2
    /usr/bin/time -f %M -o "$tmp/$name.rss" \
        "$bin" generate "${scene[@]}" -o "$tmp/$name.vol" --json > "$tmp/$name.gen.json"
    "$bin" stats "$tmp/$name.vol" --json > "$tmp/$name.stats.json"
    rm "$tmp/$name.vol"
done
python3 - "$tmp" "${crumbs[@]}" <<'EOF'
import json, sys
tmp, names = sys.argv[1], sys.argv[2:]
runs = [{
    "name": n,
    "generate": json.load(open(f"{tmp}/{n}.gen.json")),
    "stats": json.load(open(f"{tmp}/{n}.stats.json")),
    "peak_mb": int(open(f"{tmp}/{n}.rss").read().split()[-1]) / 1024,
} for n in names]
json.dump(runs, open(f"{tmp}/crumb.json", "w"))
EOF

mkdir -p docs/data
for f in meta sweep-quick sweep-quick-pan1 sweep-full bench-default bench-lamp profile paper ode crumb; do
    if [[ -f "$tmp/$f.json" ]]; then
        python3 -m json.tool --indent 1 "$tmp/$f.json" > "docs/data/$f.json"
    fi
done
python3 scripts/docs_md.py docs/data docs
