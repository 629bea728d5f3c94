#!/usr/bin/env bash
# Bring up a virtual CAN interface (default vcan0) on a Linux machine whose kernel has vcan.
# Needs root (or CAP_NET_ADMIN). Usage: scripts/vcan-up.sh [IFACE]
set -euo pipefail
iface="${1:-vcan0}"
if ! ip link show "$iface" >/dev/null 2>&1; then
    modprobe vcan 2>/dev/null || true
    ip link add dev "$iface" type vcan
fi
ip link set up "$iface"
ip -details link show "$iface"
