#!/bin/sh
# The Debian/Ubuntu packages RobPath needs beside Python: the libraries Qt loads (offscreen and in a real
# window), Python's venv module, and a virtual display for screenshots. Run as root or with sudo.
set -eu
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
    python3-venv \
    libglib2.0-0 libdbus-1-3 libx11-6 libxkbcommon0 libfontconfig1 libegl1 libgl1 \
    libxcb-cursor0 libxcb-icccm4 libxcb-image0 libxcb-keysyms1 libxcb-render-util0 libxcb-render0 \
    libxcb-shape0 libxcb-util1 libxcb-xkb1 libxkbcommon-x11-0 \
    xvfb xauth >/dev/null
