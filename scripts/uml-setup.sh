#!/usr/bin/env bash
# Set up a user-mode Linux (UML) kernel that runs guest processes on this host, for
# scripts/uml-run.sh (SocketCAN vcan0 where the host kernel has no CAN). Tries, in order:
#   sid     Debian sid's user-mode-linux (7.2: it sizes the XSAVE buffer from the host, so it runs on
#           CPUs with AMX, where 6.1 and 6.12 die with 'ptrace set fp regs failed'; with seccomp=on
#           where it boots so, the fastest guest), downloaded with trixie's glibc (it needs 2.38,
#           bookworm has 2.36) through a private apt source list (the system's sources and lists stay
#           untouched), the binary pointed at that glibc with patchelf. Sid moves and cannot be pinned:
#   shim    the system's UML (bookworm: 6.1) with an LD_PRELOAD shim that widens its short XSAVE
#           writes (scripts/uml/xstate-shim.c; needs a C compiler);
#   system  the system's UML as it is (runs where the CPU has no AMX).
# The first that boots a guest, loads the CAN modules and brings vcan0 up wins; it is written to
# DIR/uml.env (UML, UML_MODULES, UML_PRELOAD, UML_ARGS, UML_ROUTE) for '. DIR/uml.env', and said on stdout.
#
#   scripts/uml-setup.sh [DIR]          # default /var/tmp/auv-uml (not /tmp: the guest mounts a tmpfs there)
#   UML_ROUTE=shim scripts/uml-setup.sh # these routes only (sid, shim, system)
# Exit 0: a route works; 77: none does (the reasons on stderr). Needs root for apt-get only when
# user-mode-linux, busybox-static or patchelf are missing.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dir="${1:-/var/tmp/auv-uml}"
mkdir -p "$dir" && dir="$(cd "$dir" && pwd)"
case "$dir" in /tmp/*|/dev/*) echo "uml-setup: $dir is under /tmp or /dev, which the guest mounts over" >&2; exit 2 ;; esac
routes="${UML_ROUTE:-sid shim system}"
log="$dir/setup.log"
: > "$log"
say() { echo "uml-setup: $*"; }
why() { echo "uml-setup: route $1 failed: $2" >&2; }

apt_install() {   # the packages a route needs from the system's own suite
    local missing=()
    for p in "$@"; do dpkg -s "$p" > /dev/null 2>&1 || missing+=("$p"); done
    [ ${#missing[@]} -eq 0 ] && return 0
    command -v apt-get > /dev/null && [ "$(id -u)" = 0 ] || { echo "needs ${missing[*]} (apt-get as root)"; return 1; }
    apt-get install -y -q "${missing[@]}" >> "$log" 2>&1 \
        || { apt-get update -q >> "$log" 2>&1 && apt-get install -y -q "${missing[@]}" >> "$log" 2>&1; } \
        || { echo "apt-get install ${missing[*]} failed (see $log)"; return 1; }
}

check() {   # UML UML_MODULES UML_PRELOAD [UML_ARGS]: does a guest run a command with vcan0 up?
    UML="$1" UML_MODULES="$2" UML_PRELOAD="$3" UML_ARGS="${4:-}" "$here/uml-run.sh" --timeout 120 --share "$dir/check" -- \
        sh -c 'cat /sys/class/net/vcan0/type' > "$dir/check.out" 2>> "$log" && grep -qx 280 "$dir/check.out"   # ARPHRD_CAN
}

write_env() {   # ROUTE UML UML_MODULES UML_PRELOAD [UML_ARGS]
    printf 'export UML_ROUTE=%q UML=%q UML_MODULES=%q UML_PRELOAD=%q UML_ARGS=%q\n' "$1" "$2" "$3" "$4" "${5:-}" \
        > "$dir/uml.env"
    local kver; kver="$("$2" --version 2>/dev/null | tail -1)"
    say "route $1: user-mode Linux $kver ($2${4:+, LD_PRELOAD $4}${5:+, $5}); '. $dir/uml.env' for scripts/uml-run.sh"
}

system_uml() {
    local err; err="$(apt_install user-mode-linux busybox-static)" || { why system "$err"; return 1; }
    local uml mods; uml="$(command -v linux)"; mods="$(ls -d /usr/lib/uml/modules/* 2>/dev/null | head -1)"
    [ -n "$uml" ] && [ -n "$mods" ] || { why system "no linux binary or module tree after installing user-mode-linux"; return 1; }
    echo "$uml $mods"
}

route_system() {
    local s; s="$(system_uml)" || return 1
    set -- $s
    if check "$1" "$2" ""; then write_env system "$1" "$2" ""; return 0; fi
    why system "no guest ran with $1 ($(tail -1 "$log"))"; return 1
}

route_sid() {
    local err; err="$(apt_install busybox-static patchelf)" || { why sid "$err"; return 1; }
    local a="$dir/apt" k="$dir/sid"
    mkdir -p "$a/lists/partial" "$a/cache/archives/partial" "$a/dl" "$k"
    # the same archive the system's apt uses (its first active 'deb URI' or 'URIs:'), or UML_DEBIAN_MIRROR
    local uri="${UML_DEBIAN_MIRROR:-}"
    [ -n "$uri" ] || uri="$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources 2>/dev/null \
        | sed -nE 's/^(URIs:[[:space:]]*|deb[[:space:]]+(\[[^]]*\][[:space:]]+)?)(https?:\/\/[^[:space:]]+\/debian\/?)([[:space:]].*)?$/\3/p' | head -1)"
    uri="${uri:-http://deb.debian.org/debian}"
    printf 'deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] %s sid main\ndeb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] %s trixie main\n' \
        "$uri" "$uri" > "$a/sources.list"
    local O=(-o "Dir::Etc::SourceList=$a/sources.list" -o Dir::Etc::SourceParts=/dev/null
             -o "Dir::State::Lists=$a/lists" -o "Dir::Cache=$a/cache" -o APT::Sandbox::User=root)
    apt-get "${O[@]}" update -q >> "$log" 2>&1 || { why sid "apt-get update of sid and trixie failed (see $log)"; return 1; }
    local umlv libcv
    umlv="$(apt-cache "${O[@]}" madison user-mode-linux | awk -F'|' '$3 ~ /sid/ {gsub(/ /,"",$2); print $2; exit}')"
    libcv="$(apt-cache "${O[@]}" madison libc6 | awk -F'|' '$3 ~ /trixie/ {gsub(/ /,"",$2); print $2; exit}')"
    [ -n "$umlv" ] && [ -n "$libcv" ] || { why sid "sid has no user-mode-linux or trixie no libc6"; return 1; }
    (cd "$a/dl" && rm -f ./*.deb && apt-get "${O[@]}" download "user-mode-linux=$umlv" "libc6=$libcv" >> "$log" 2>&1) \
        || { why sid "apt-get download user-mode-linux=$umlv libc6=$libcv failed (see $log)"; return 1; }
    rm -rf "$k" "$a/x" && mkdir -p "$k" "$a/x"
    for d in "$a"/dl/*.deb; do dpkg -x "$d" "$a/x"; done
    local bin; bin="$(ls "$a"/x/usr/bin/linux* 2>/dev/null | head -1)"
    local mods; mods="$(ls -d "$a"/x/usr/lib/uml/modules/* 2>/dev/null | head -1)"
    [ -n "$bin" ] && [ -n "$mods" ] || { why sid "user-mode-linux $umlv has no kernel binary or modules"; return 1; }
    cp "$bin" "$k/linux"
    cp "$a"/x/usr/lib/x86_64-linux-gnu/libc.so.6 "$a"/x/usr/lib/x86_64-linux-gnu/ld-linux-x86-64.so.2 "$k/"
    patchelf --set-interpreter "$k/ld-linux-x86-64.so.2" --set-rpath "$k" "$k/linux" \
        || { why sid "patchelf failed"; return 1; }
    # seccomp=on: system calls trapped by seccomp rather than ptrace (7.x; ~1.5x faster round trips)
    if check "$k/linux" "$mods" "" seccomp=on; then write_env sid "$k/linux" "$mods" "" seccomp=on; return 0; fi
    if check "$k/linux" "$mods" ""; then write_env sid "$k/linux" "$mods" ""; return 0; fi
    why sid "no guest ran with user-mode-linux $umlv ($(tail -1 "$log"))"; return 1
}

route_shim() {
    local s; s="$(system_uml)" || return 1
    set -- $s
    command -v cc > /dev/null || { why shim "no C compiler (cc) for scripts/uml/xstate-shim.c"; return 1; }
    cc -shared -fPIC -O2 -o "$dir/xstate-shim.so" "$here/uml/xstate-shim.c" -ldl >> "$log" 2>&1 \
        || { why shim "cc failed on scripts/uml/xstate-shim.c (see $log)"; return 1; }
    if check "$1" "$2" "$dir/xstate-shim.so"; then write_env shim "$1" "$2" "$dir/xstate-shim.so"; return 0; fi
    why shim "no guest ran with $1 and the shim ($(tail -1 "$log"))"; return 1
}

for r in $routes; do
    case "$r" in
        sid|shim|system) "route_$r" && exit 0 ;;
        *) echo "uml-setup: UML_ROUTE=$r: allowed: sid, shim, system" >&2; exit 2 ;;
    esac
done
rm -f "$dir/uml.env"
echo "uml-setup: no user-mode Linux runs a guest here (tried: $routes)" >&2
exit 77
