#!/usr/bin/env bash
# Renders the model pictures of docs/images with `opspace view --html` and a
# headless Chromium (Debian's `chromium` package: apt-get install chromium).
# Usage: bash docs/make_pictures.sh   (from the repository's root)
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
tmp=$(mktemp -d)
shot() {  # name robot [view args...]
  local name=$1 robot=$2
  shift 2
  .venv/bin/opspace view "$robot" --no-wait --html "$tmp/$name.html" "$@"
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$tmp/profile-$name" --enable-unsafe-swiftshader \
    --use-angle=swiftshader --window-size=1000,800 --virtual-time-budget=8000 \
    --screenshot="$out/$name.png" "file://$tmp/$name.html" 2>/dev/null
}
shot puma560_home puma560 --pose home
shot puma560_qA puma560 --pose qA
shot puma560_xr4000_home puma560_xr4000 --pose home
shot planar2r_singular150 planar2r --pose singular150
rm -rf "$tmp"
