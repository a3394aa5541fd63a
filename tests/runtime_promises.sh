#!/bin/sh
# runtime_promises.sh - the promises runtime/ makes, checked on its objects:
#  1. C99 pedantic, -Wconversion, -Werror clean with gcc and clang;
#  2. no floating point: builds with -mgeneral-regs-only (the compiler
#     refuses any float or double operation);
#  3. no heap, no stdio, no exit: the only undefined symbols are memcpy,
#     memset and (with zstd) zstd's own;
#  4. no global state: no writable data or bss symbols;
#  5. freestanding without zstd: -ffreestanding -nostdlib links with only
#     memcpy/memset provided.
set -eu
B=${B:-build}
out=$B/promises
rm -rf "$out"
mkdir -p "$out"
WARN="-std=c99 -pedantic -Wall -Wextra -Wconversion -Werror"
fails=0
say() { printf '%s\n' "$*"; }
bad() { printf 'FAIL: %s\n' "$*" >&2; fails=$((fails + 1)); }

for cc in gcc clang; do
    command -v $cc >/dev/null 2>&1 || { bad "$cc not installed"; continue; }
    for zstd in "" "-DPTLF_NO_ZSTD"; do
        tag="$cc${zstd:+-nozstd}"
        mkdir -p "$out/$tag"
        for f in runtime/*.c; do
            o="$out/$tag/$(basename "$f" .c).o"
            if ! $cc $WARN -O2 $zstd -Iruntime -c "$f" -o "$o" 2>"$o.err"; then
                bad "$cc $zstd: $f does not compile cleanly: $(head -n 3 "$o.err")"
            fi
        done
        # 2: no floating point anywhere in the runtime.
        for f in runtime/*.c; do
            if ! $cc $WARN -O2 $zstd -mgeneral-regs-only -Iruntime -c "$f" -o "$out/fp.o" 2>"$out/fp.err"; then
                bad "$cc $zstd: $f uses floating point: $(head -n 3 "$out/fp.err")"
            fi
        done
        # 3 and 4: symbols.
        ld -r -o "$out/$tag/all.o" "$out/$tag"/[a-z]*[a-z].o
        undef=$(nm -u "$out/$tag/all.o" | awk '{print $2}' | sort -u | grep -v '^ZSTD_' | grep -vx 'memcpy\|memset' || true)
        [ -z "$undef" ] || bad "$tag: runtime references $(echo $undef)"
        data=$(nm "$out/$tag/all.o" | awk '$2 ~ /^[DdBbCGgSs]$/ {print $3}' | sort -u || true)
        [ -z "$data" ] || bad "$tag: runtime has writable global state: $(echo $data)"
    done
done

# 5: freestanding link, with our own memcpy/memset as a device would.
cat > "$out/libc_min.c" <<'EOF'
#include <stddef.h>
void *memcpy(void *d, const void *s, size_t n)
{ unsigned char *a = d; const unsigned char *b = s; while (n--) *a++ = *b++; return d; }
void *memset(void *d, int c, size_t n)
{ unsigned char *a = d; while (n--) *a++ = (unsigned char)c; return d; }
EOF
if gcc -std=c99 -O2 -ffreestanding -nostdlib -shared -fPIC -DPTLF_NO_ZSTD -Iruntime \
       -Wl,--no-undefined runtime/*.c "$out/libc_min.c" -o "$out/freestanding.so" 2>"$out/fs.err"; then
    say "freestanding: runtime links with -ffreestanding -nostdlib and only memcpy/memset"
else
    bad "freestanding link failed: $(head -n 5 "$out/fs.err")"
fi

if [ $fails -ne 0 ]; then
    echo "runtime promises: $fails failures" >&2
    exit 1
fi
say "runtime promises: gcc and clang clean, no floating point, no heap/stdio, no globals"
