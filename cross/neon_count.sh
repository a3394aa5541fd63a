#!/bin/sh
# neon_count.sh - instructions per pixel of the relight kernels on ARM,
# counted as callgrind counts them on x86-64 (bench-relight,
# bench-relight-model, bench-relight-image): there is no ARM machine here,
# so qemu-user runs the benchmarks one instruction per block
# (-singlestep) and logs each instruction the relight's code executes
# (-d exec, -dfilter on the address range of runtime/relight*.c, where
# the per-frame work is: preparing the light and the rows; the decoder's
# opening and checks are left out); a frame's count is
# that of `--callgrind 1` less that of `--callgrind 0`, over 512x512
# pixels. Each kernel twice: NEON and the scalar block loop
# (-DPTLF_NO_SIMD), on aarch64 and on arm32 with -mfpu=neon, -O3 as the
# x86-64 benchmarks build. Instructions, not time: a memcpy's ratio needs
# the hardware.
# usage: sh cross/neon_count.sh   (make bench-neon; needs the cross
# compilers and qemu-user of tools/deps.sh)
set -eu
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
for t in aarch64-linux-gnu-gcc arm-linux-gnueabihf-gcc qemu-aarch64 qemu-arm; do
    command -v $t >/dev/null 2>&1 || { echo "bench-neon: SKIPPED (no $t)"; exit 0; }
done
FLAGS="-std=c11 -O3 -static -Iruntime -Itests/unit -DPTLF_NO_ZSTD -D_POSIX_C_SOURCE=200809L"

# count QEMU BIN ARGS...: instructions executed in the runtime's code
count() {
    q=$1
    bin=$2
    shift 2
    rm -f "$T/fifo"
    mkfifo "$T/fifo"
    wc -l <"$T/fifo" >"$T/n" &
    w=$!
    $q -singlestep -d nochain,exec -dfilter "$(cat "$bin.range")" -D "$T/fifo" "$bin" "$@" >/dev/null
    wait $w
    cat "$T/n"
}

# frame QEMU BIN ARGS...: instructions a pixel of one frame (x100)
frame() {
    q=$1
    bin=$2
    shift 2
    a=$(count "$q" "$bin" "$@" 0)
    b=$(count "$q" "$bin" "$@" 1)
    echo $(((b - a) * 100 / 262144))
}

# build ARCH CC EXTRA NAME SRC: the benchmark linked with the runtime,
# and the address range of the runtime's code in it
build() {
    mkdir -p "$T/$1$4"
    for f in runtime/*.c; do
        # shellcheck disable=SC2086
        $2 $FLAGS $3 -c "$f" -o "$T/$1$4/$(basename "$f" .c).o"
    done
    # shellcheck disable=SC2086
    $2 $FLAGS $3 -o "$T/$1$4/$5" "bench/$5.c" "$T/$1$4"/*.o -lm
    nm=$(echo "$2" | sed 's/gcc$/nm/')
    # the relight's objects (relight, relight_image, relight_model,
    # relight_modes: linked one after the other): the per-frame work,
    # without the decoder's opening and checks, which both runs share
    $nm --defined-only "$T/$1$4"/relight*.o | awk '$2 ~ /^[tT]$/ {print $3}' | sort -u >"$T/syms"
    $nm -n "$T/$1$4/$5" | awk '$2 ~ /^[tTwW]$/ {print $1, $3}' >"$T/all"
    awk 'NR == FNR { s[$1] = 1; next }
         { if (inrt && !($2 in s)) { print "0x" lo "..0x" $1; done = 1; exit }
           if ($2 in s) { if (!inrt) lo = $1; inrt = 1 } }
         END { if (!done) exit 1 }' "$T/syms" "$T/all" >"$T/$1$4/$5.range"
}

printf '%-34s %10s %10s %10s %10s\n' "512x512 RGB888, instructions/pixel" "a64 NEON" "a64 scalar" "a32 NEON" "a32 scalar"
for arch in aarch64 arm32; do
    case $arch in
        aarch64) cc=aarch64-linux-gnu-gcc ex="" ;;
        arm32) cc=arm-linux-gnueabihf-gcc ex="-mfpu=neon" ;;
    esac
    for prog in relight_bench image_bench; do
        build $arch $cc "$ex" "" $prog
        build $arch $cc "$ex -DPTLF_NO_SIMD" -scalar $prog
    done
done
row() {
    label=$1
    prog=$2
    shift 2
    printf '%-34s' "$label"
    for v in aarch64 aarch64-scalar arm32 arm32-scalar; do
        case $v in aarch64*) q=qemu-aarch64 ;; *) q=qemu-arm ;; esac
        n=$(frame $q "$T/$v/$prog" "$@")
        printf ' %10s' "$((n / 100)).$(printf '%02d' $((n % 100)))"
    done
    echo
}
row "profile 1 camera (PTM6 + chroma)" relight_bench --callgrind
row "profile 3 camera (QUAD9, horizon, bits)" relight_bench --model --callgrind
for c in 0 1 2 3 4 5; do
    name=$(qemu-aarch64 "$T/aarch64/image_bench" --callgrind $c 0 | sed 's/relit 0 frames of //')
    row "profile 4 $name" image_bench --callgrind $c
done
