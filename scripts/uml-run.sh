#!/usr/bin/env bash
# Run a command inside a user-mode Linux (UML) guest where vcan0 is up: real SocketCAN on a host
# whose kernel has no CAN (Debian's user-mode-linux package ships can, can-raw and vcan modules).
#
#   scripts/uml-run.sh [--share DIR] [--timeout S] -- COMMAND [ARGS...]
#   scripts/uml-run.sh --check          # can a guest run here? exit 0, or 77 with the reason
#
# The guest's root is the host's, read-only through hostfs (so .venv works inside), /tmp is a tmpfs,
# the current directory (a checkout, wherever it is: under /tmp too) and DIR (default: none) are
# mounted read-write at their own paths, the CAN modules are loaded
# from the package's tree (can, can-raw, can-dev, vcan with insmod, in that order: no modules.dep is shipped; vcan needs
# can-dev since Linux 6.0),
# vcan0 is brought up, and COMMAND runs in the current directory with this environment (MPLCONFIGDIR
# in the guest's /tmp unless set). Its output streams back as it comes, then its exit status; exit
# 77 means the guest could not run it (the reason on stderr). Nothing is left in DIR or the
# current directory but what COMMAND writes.
# Needs: apt-get install user-mode-linux busybox-static, or the kernel scripts/uml-setup.sh finds
# (UML, UML_MODULES, UML_PRELOAD from its uml.env). UML's RAM file goes to /dev/shm (a tmpfs).
set -euo pipefail

UML="${UML:-$(command -v linux || true)}"
BUSYBOX="${BUSYBOX:-/bin/busybox}"
share=""
timeout_s=300
check=0
while [ $# -gt 0 ]; do
    case "$1" in
        --share) share="$2"; shift 2 ;;
        --timeout) timeout_s="$2"; shift 2 ;;
        --check) check=1; shift ;;
        --) shift; break ;;
        *) break ;;
    esac
done
if [ $check -eq 1 ]; then set -- true; fi
if [ $# -eq 0 ]; then echo "usage: $0 [--share DIR] [--timeout S] -- COMMAND [ARGS...] | --check" >&2; exit 2; fi
skip() { echo "uml-run: $*" >&2; exit 77; }
[ -n "$UML" ] && [ -x "$UML" ] || skip "no user-mode Linux kernel (apt-get install user-mode-linux)"
[ -x "$BUSYBOX" ] || skip "no static busybox at $BUSYBOX (apt-get install busybox-static)"
kver="$("$UML" --version 2>/dev/null | tail -1 | tr -d '\r' || true)"
# the kernel's module tree (UML_MODULES: another kernel's, e.g. one unpacked from a newer package)
mods="${UML_MODULES:-$(ls -d /usr/lib/uml/modules/* 2>/dev/null | head -1)}"
[ -n "$mods" ] && [ -d "$mods/kernel" ] || skip "no UML module tree (${mods:-/usr/lib/uml/modules/*}; set UML_MODULES)"

# the init script must be visible in the guest's root (the host's /): not under /tmp or /dev,
# which the guest mounts over
work="$(mktemp -d /var/tmp/uml-run.XXXXXX)"
trap 'rm -rf "$work"' EXIT
# the command's output and exit status: in a folder of this run's, mounted read-write in the guest
io="$work/io"
mkdir -p "$io"
# read-write in the guest at their own paths: the current directory (where COMMAND runs and writes,
# e.g. --out out/vcan), DIR, this run's io folder; shorter paths first so that one inside another
# is mounted over it, not under it
mounts="$(pwd -P)"
if [ -n "$share" ]; then mkdir -p "$share"; mounts="$mounts
$(cd "$share" && pwd -P)"; fi
mounts="$mounts
$io"
mount_lines=""
while IFS= read -r m; do
    [ "$m" = "/" ] && continue
    case "$m" in *"'"*) echo "uml-run: cannot mount a path with a quote in the guest: $m" >&2; exit 2 ;; esac
    mount_lines="$mount_lines\$B mkdir -p '$m' 2>/dev/null; \$B mount -t hostfs -o '$m' none '$m' || echo 'uml-run: could not mount $m' >> '$io/out'
"
done < <(printf '%s\n' "$mounts" | awk '{ print length($0) "\t" $0 }' | sort -n -u | cut -f2-)
# the environment for the guest's busybox sh: POSIX 'export NAME=value' lines (bash's own export -p
# writes 'declare -x', which busybox rejects, and the guest got none of the host's variables)
(set -o posix; export -p) > "$work/env"
printf '%q ' "$@" > "$work/cmd"
cat > "$work/init" <<EOF
#!$BUSYBOX sh
B=$BUSYBOX
\$B mount -t proc proc /proc
\$B mount -t sysfs sysfs /sys
\$B mount -t tmpfs tmpfs /tmp
\$B mount -t tmpfs tmpfs /dev/shm 2>/dev/null
$mount_lines
K=$mods/kernel
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do \$B insmod \$K/\$m || echo "insmod \$m failed" >> "$io/out"; done
# the default socket buffers stay the kernel's (~200 kB, a few hundred frames): the bus ports ask
# for their own (configs/wire/spec.py SOCKETCAN_RCVBUF), as on a vehicle; the ceilings are raised so
# a port that asks with SO_RCVBUF rather than SO_RCVBUFFORCE gets it too
echo 8388608 > /proc/sys/net/core/rmem_max; echo 8388608 > /proc/sys/net/core/wmem_max
\$B ip link add dev vcan0 type vcan && \$B ip link set up vcan0 && \$B ip link set vcan0 txqueuelen 10000
. "$work/env"
export AUV_UML_GUEST=1
# matplotlib's cache: the host's home is read-only here
[ -n "\${MPLCONFIGDIR:-}" ] || export MPLCONFIGDIR=/tmp/matplotlib
cd "$PWD"
( PYTHONUNBUFFERED=1 sh -c "\$(cat $work/cmd)" ) >> "$io/out" 2>&1
echo \$? > "$io/status"
\$B sync
\$B poweroff -f
EOF
chmod +x "$work/init"
: > "$io/out"
# (a subshell: a kernel that aborts must not make this shell print "Aborted")
{ ( TMPDIR=/dev/shm exec env ${UML_PRELOAD:+LD_PRELOAD="$UML_PRELOAD"} timeout "$timeout_s" "$UML" mem=1024M root=/dev/root rootfstype=hostfs rootflags=/ ro \
    init="$work/init" ${UML_ARGS:-} con=null con0=fd:0,fd:1 < /dev/null > "$work/console.log" 2>&1 ); } 2>/dev/null &
guest=$!
if [ $check -eq 1 ]; then
    wait "$guest" || true
else
    # the command's output as it comes (the guest writes it through hostfs), not only at its end
    tail -n +1 -s 0.2 --pid="$guest" -f "$io/out" 2>/dev/null || true
    wait "$guest" || true
fi
if [ -f "$io/status" ]; then
    exit "$(cat "$io/status")"
fi
reason="the guest did not run the command"
if grep -q "ptrace set fp regs failed" "$work/console.log"; then
    reason="UML ($kver) cannot run user processes on this CPU: ptrace set fp regs failed (the host's XSAVE area, e.g. with AMX, is larger than this UML kernel handles)"
elif grep -q "Attempted to kill init" "$work/console.log"; then
    reason="the guest's init died ($(grep -o 'exitcode=0x[0-9a-f]*' "$work/console.log" | head -1))"
elif ! grep -q "Checking that ptrace can change system call numbers...OK" "$work/console.log"; then
    reason="UML could not start (ptrace forbidden?)"
fi
[ -n "${UML_KEEP_CONSOLE:-}" ] && cp "$work/console.log" "$UML_KEEP_CONSOLE"
skip "$reason (UML_KEEP_CONSOLE=FILE keeps the guest's console)"
