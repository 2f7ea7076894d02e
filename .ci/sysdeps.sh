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
# Engines the export tests run (make test: ENGINE_DEBS="chromium blender"); required, not optional:
# the engine tests fail (never skip) on CI when these are missing. node/npm install the test's npm packages.
for p in ${ENGINE_DEBS:-}; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "${ENGINE_DEBS:-}" ]; then
  command -v node >/dev/null 2>&1 || missing="$missing nodejs"
  command -v npm >/dev/null 2>&1 || missing="$missing npm"
fi
# Optional packages (Xvfb + xdotool for the window tests): installed when root, else a hint; never fatal.
optional=""
for p in ${OPTIONAL_DEBS:-}; do dpkg -s "$p" >/dev/null 2>&1 || optional="$optional $p"; done
if [ -n "$optional" ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "sysdeps: installing optional:$optional" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $optional >/dev/null 2>&1 || \
      { apt-get update -qq >/dev/null 2>&1; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $optional >/dev/null 2>&1; } || \
      echo "sysdeps: could not install$optional (window tests will skip)" >&2
  else
    echo "sysdeps: optional packages missing:$optional (window tests will skip; as root: apt-get install -y$optional)" >&2
  fi
fi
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
