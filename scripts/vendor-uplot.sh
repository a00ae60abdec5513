#!/usr/bin/env bash
# Refreshes the console's vendored uPlot from the npm registry:
#   scripts/vendor-uplot.sh 1.6.32
set -euo pipefail
version=${1:?usage: $0 VERSION}
cd "$(dirname "${BASH_SOURCE[0]}")/.."
dest=services/console/web/vendor/uplot
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && npm pack --silent "uplot@$version" >/dev/null && tar xzf uplot-*.tgz)
cp "$tmp/package/dist/uPlot.iife.min.js" "$tmp/package/dist/uPlot.min.css" "$tmp/package/LICENSE" "$dest/"
sed -i "s/uPlot [0-9.]* (vendored)/uPlot $version (vendored)/; s/uplot@[0-9.]*/uplot@$version/" "$dest/README.md"
echo "vendored uPlot $version into $dest"
