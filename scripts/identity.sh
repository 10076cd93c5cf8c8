#!/usr/bin/env bash
# Byte-identity of two miga binaries' images, for changes meant to leave behaviour unchanged:
#   scripts/identity.sh BEFORE_BINARY AFTER_BINARY [SIZE=128] [WIDTH=160] [HEIGHT=110]
# renders the built-in slice, every preset (density f32 and auto), the scene files in scenes/,
# the built-in slice with each light method and shadow mode, and the Mitsuba fixtures'
# physically lit scenes, with both binaries, and
# prints a markdown table of the PNG+EXR hashes. Exit 1 if any pair differs or fails.
set -u
before=$1; after=$2; size=${3:-128}; w=${4:-160}; h=${5:-110}
cd "$(dirname "$0")/.."
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
fail=0
row() {  # row LABEL ARGS...  (SIZED=0 row ...: the scene's own volume and image size)
  local label=$1; shift
  local args=(render "$@")
  [ "${SIZED:-1}" = 1 ] && args+=(--size "$size" --width "$w" --height "$h")
  if ! "$before" "${args[@]}" -o "$d/b.png" --exr "$d/b.exr" >/dev/null 2>"$d/b.err"; then
    echo "| $label | before failed: $(tail -1 "$d/b.err") | | |"; fail=1; return
  fi
  if ! "$after" "${args[@]}" -o "$d/a.png" --exr "$d/a.exr" >/dev/null 2>"$d/a.err"; then
    echo "| $label | | after failed: $(tail -1 "$d/a.err") | |"; fail=1; return
  fi
  local hb ha same=yes
  hb=$(cat "$d/b.png" "$d/b.exr" | sha256sum | cut -c1-16)
  ha=$(cat "$d/a.png" "$d/a.exr" | sha256sum | cut -c1-16)
  [ "$hb" = "$ha" ] || { same=NO; fail=1; }
  echo "| $label | \`$hb\` | \`$ha\` | $same |"
}
echo "| render | before (sha256 of PNG + EXR) | after | same |"
echo "| --- | --- | --- | --- |"
presets=$("$before" presets | awk '{print $1}')
for p in default $presets; do
  for fmt in f32 auto; do
    if [ "$p" = default ]; then row "built-in slice, $fmt" --density-format "$fmt"
    else row "$p, $fmt" --preset "$p" --density-format "$fmt"; fi
  done
done
for f in scenes/*.toml; do row "$f" "$f"; done
for m in march sweep shear; do row "built-in slice, light method $m" --light-method "$m"; done
for s in naive none; do row "built-in slice, shadows $s" --shadows "$s"; done
# Physically lit scenes (phase function, multiple scattering, sky) on the Mitsuba fixtures.
for f in single_g05 multi_g0 multi_g05 multi_backlit_g05 sky_multi sky_single; do
  SIZED=0 row "tests/fixtures/mitsuba/$f.toml" "tests/fixtures/mitsuba/$f.toml"
done
exit $fail
