#!/bin/sh
# Check the system libraries the GL side needs (EGL + Mesa llvmpipe) and python3-venv.
# Missing and root: install them with apt-get. Missing and not root: say what to install.
set -u
missing=""
have_file() { for f in "$@"; do [ -e "$f" ] && return 0; done; return 1; }
have_lib() { ldconfig -p 2>/dev/null | grep -q "$1" || have_file /usr/lib/*/"$1" /usr/lib/"$1"; }
have_lib libEGL.so.1        || missing="$missing libegl1"
have_lib libEGL_mesa.so.0   || missing="$missing libegl-mesa0"
have_file /usr/lib/*/dri/swrast_dri.so /usr/lib/dri/swrast_dri.so || missing="$missing libgl1-mesa-dri"
have_lib libGL.so.1         || missing="$missing libgl1"
python3 -c "import venv, ensurepip" >/dev/null 2>&1 || missing="$missing python3-venv"
[ -n "${EXTRA_DEBS:-}" ] && for p in $EXTRA_DEBS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "sysdeps: installing:$missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq $missing >/dev/null || { echo "sysdeps: apt-get install$missing failed" >&2; exit 1; }
else
  echo "sysdeps: missing system packages:$missing" >&2
  echo "sysdeps: run as root: apt-get install -y$missing" >&2
  exit 1
fi
