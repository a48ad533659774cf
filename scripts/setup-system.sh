#!/usr/bin/env bash
# Installs the Debian packages ambinav needs (headless GL, speech, a browser for the page tests)
# when running as root and they are missing; otherwise says what is missing.
set -euo pipefail
PKGS=(libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6 espeak-ng sox chromium chromium-driver)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  echo "installing system packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "ambinav: missing system packages: ${missing[*]} (install them with apt-get as root)" >&2
  exit 1
fi
