#!/usr/bin/env bash
# Installs the Debian packages graspsim needs, if any are missing. Idempotent.
set -euo pipefail
pkgs=(libmujoco-dev libosmesa6-dev libclang-dev pkg-config)
if [ "${1:-}" = "--wgpu" ]; then pkgs+=(mesa-vulkan-drivers); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
