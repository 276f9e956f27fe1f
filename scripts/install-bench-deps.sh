#!/usr/bin/env bash
# Installs what bench/plot.py needs beyond the build dependencies (scripts/install-deps.sh): Debian's matplotlib
# (which brings Pillow), run by /usr/bin/python3 so no pip or virtual environment is involved.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
if ! dpkg-query -W -f='${Status}' python3-matplotlib 2>/dev/null | grep -q "install ok installed"; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends python3-matplotlib python3-pil
fi
/usr/bin/python3 -c "import matplotlib, PIL; print('install-bench-deps: matplotlib', matplotlib.__version__)"
