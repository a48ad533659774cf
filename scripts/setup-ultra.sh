#!/usr/bin/env bash
# make ultra: .venv-ultra = the project's .venv plus torch, torchvision and ultralytics, for the
# optional detector yolo:PATH and segmenter sam:PATH (tests/perception/test_ultra.py runs them in it).
#
#   bash scripts/setup-ultra.sh [MAIN_VENV] [ULTRA_VENV]     # defaults: .venv .venv-ultra
#
# A venv of its own because the torch that torchvision needs (2.14.1, a CUDA build that runs on the
# CPU, about 5.5 GB) is not the one the rest of the project may meet; the project and its other
# dependencies are not installed twice: a .pth file adds the main venv's site-packages after its own.
set -euo pipefail
cd "$(dirname "$0")/.."
MAIN=${1:-.venv}
ULTRA=${2:-.venv-ultra}

base=$("$MAIN/bin/python" -c 'import sys; print(sys._base_executable)')
test -x "$ULTRA/bin/python" || "$base" -m venv "$ULTRA"
py="$ULTRA/bin/python"
# pip -q still warns about every local index folder a name is missing from.
quiet() { "$@" 2> >(grep -v 'is ignored: it is neither a file nor a directory' >&2); }
quiet "$py" -m pip install -q -c constraints.txt torch torchvision psutil polars ultralytics-thop
# ultralytics itself without its declared dependencies: it asks for opencv-python (the GUI build,
# which would clash with the headless cv2 the project has), and for nvidia-ml-py and
# ultralytics-platform, which only its GPU report and hub client use.
quiet "$py" -m pip install -q -c constraints.txt --no-deps ultralytics

own=$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
main=$("$MAIN/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
main=$(cd "$main" && pwd)
# addsitedir (not a bare path line) so the main venv's own .pth files, the editable ambinav among
# them, are read too.
echo "import site; site.addsitedir('$main')" > "$own/ambinav-main-venv.pth"

# The command line, run by this interpreter (as pip writes a console script).
printf '#!%s\nimport sys\nfrom ambinav.cli import main\nsys.exit(main())\n' \
  "$(cd "$ULTRA/bin" && pwd)/python" > "$ULTRA/bin/ambinav"
chmod +x "$ULTRA/bin/ambinav"

cfg=$(mktemp -d)  # ultralytics writes a settings file at import: not into $HOME for this check
trap 'rm -rf "$cfg"' EXIT
YOLO_CONFIG_DIR=$cfg YOLO_OFFLINE=true YOLO_VERBOSE=false "$py" -c 'import sys, torch, torchvision, ultralytics, ambinav.perception.ultra
torchvision.ops.nms(torch.zeros(1, 4), torch.zeros(1), 0.5)  # the op that fails on a mismatched pair
print(sys.prefix, "torch", torch.__version__, "torchvision", torchvision.__version__,
      "ultralytics", ultralytics.__version__)'
