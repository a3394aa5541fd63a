#!/bin/sh
# size_report.sh - code and RAM cost of the runtime per feature, as in the
# README table: .text/.data/.bss of each runtime object built -Os for this
# host (and for Cortex-M4 when arm-none-eabi-gcc is installed), and the
# workspace the decoder needs for typical limits.
set -eu
B=${B:-build}
out=$B/size
mkdir -p "$out"
report() {
    cc=$1; flags=$2; label=$3
    command -v "$cc" >/dev/null 2>&1 || return 0
    printf '\n%s (%s %s)\n' "$label" "$cc" "$flags"
    printf '%-14s %8s %6s %6s\n' object text data bss
    for f in runtime/*.c; do
        o="$out/$label-$(basename "$f" .c).o"
        $cc -std=c99 $flags -Iruntime -c "$f" -o "$o"
        size "$o" | awk -v n="$(basename "$f" .c)" 'NR==2 {printf "%-14s %8d %6d %6d\n", n, $1, $2, $3}'
    done
}
report gcc "-Os -DPTLF_NO_ZSTD" x86_64
report arm-none-eabi-gcc "-Os -mcpu=cortex-m4 -mthumb -DPTLF_NO_ZSTD" cortex-m4
