#!/usr/bin/env bash
# Fetches model files from package registries and checks their hashes; quick when they are cached.
#
#   bash scripts/fetch-models.sh [MODELS_DIR]        # default: models/
#
# ssd: the MobileNetV2-SSD (Open Images v4, 24 classes) and its label map, packed inside the npm
# package @mediapipe/objectron (Apache-2.0) in objectron_solution_packed_assets.data at the byte
# offsets that objectron_solution_packed_assets_loader.js lists.
set -euo pipefail

DIR="${1:-models}"
mkdir -p "$DIR"

NPM_PKG="@mediapipe/objectron@0.4.1675468480"
SSD_MODEL="object_detection_ssd_mobilenetv2_oidv4_fp16.tflite"
SSD_LABELS="object_detection_oidv4_labelmap.txt"
SSD_MODEL_SHA="d0a5255bf8c4f5a0bc4240741a76c41d5e939f7655078f945f50ab53a9375da6"
SSD_LABELS_SHA="c148336a65f673013609a923fdcbdeec0f49df935045029c3746a3828a0e80e0"

PY=python3
[ -x .venv/bin/python ] && PY=.venv/bin/python

sha_ok() {  # sha_ok FILE SHA256
  [ -f "$1" ] && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$2" ]
}

if sha_ok "$DIR/$SSD_MODEL" "$SSD_MODEL_SHA" && sha_ok "$DIR/$SSD_LABELS" "$SSD_LABELS_SHA"; then
  echo "models: ssd ok ($DIR/$SSD_MODEL)"
  exit 0
fi

if ! command -v npm >/dev/null; then
  echo "error: npm is needed to fetch the ssd model ($NPM_PKG); install Node.js/npm and rerun 'make models'." >&2
  exit 1
fi

TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
echo "models: fetching $NPM_PKG (about 33 MB) ..."
(cd "$TMP" && npm pack --silent "$NPM_PKG" >/dev/null)
tar -xzf "$TMP"/mediapipe-objectron-*.tgz -C "$TMP" \
  package/objectron_solution_packed_assets.data package/objectron_solution_packed_assets_loader.js

# The loader script calls loadPackage({"files": [{"filename", "start", "end"}, ...]}); cut each
# file we want out of the packed data at those offsets.
"$PY" - "$TMP/package" "$DIR" "$SSD_MODEL" "$SSD_LABELS" <<'EOF'
import json, pathlib, re, sys
pkg, out, *names = sys.argv[1:]
pkg, out = pathlib.Path(pkg), pathlib.Path(out)
js = (pkg / "objectron_solution_packed_assets_loader.js").read_text()
m = re.search(r"loadPackage\((\{.*?\})\)", js, re.S)
if not m:
    sys.exit("error: objectron_solution_packed_assets_loader.js has no loadPackage({...}) file table.")
files = {pathlib.PurePosixPath(f["filename"]).name: f for f in json.loads(m.group(1))["files"]}
data = (pkg / "objectron_solution_packed_assets.data").read_bytes()
for name in names:
    if name not in files:
        sys.exit(f"error: {name} is not listed in the packed assets ({', '.join(files)}).")
    f = files[name]
    tmp = out / (name + ".part")
    tmp.write_bytes(data[f["start"]:f["end"]])
    tmp.replace(out / name)
EOF

for pair in "$SSD_MODEL:$SSD_MODEL_SHA" "$SSD_LABELS:$SSD_LABELS_SHA"; do
  f="${pair%%:*}"; sha="${pair#*:}"
  if ! sha_ok "$DIR/$f" "$sha"; then
    echo "error: $DIR/$f does not have the expected sha256 $sha; removed it." >&2
    rm -f "$DIR/$f"
    exit 1
  fi
done
echo "models: ssd ok ($DIR/$SSD_MODEL)"
