#!/bin/sh
# install_test.sh - `make install` gives a usable library: headers, static
# and shared libraries and a pkg-config file that a program builds against.
set -eu
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
make --no-print-directory install PREFIX="$T/prefix" >/dev/null
cat >"$T/use.c" <<'C'
#include <ptlf.h>
#include <stdio.h>
int main(void)
{
    ptlf_limits lim;
    ptlf_limits_default(&lim);
    printf("%s %zu\n", ptlf_status_name(PTLF_E_CHUNK_CRC), ptlf_workspace_size(&lim) > 0);
    return ptlf_crc32c(0, "123456789", 9) == 0xE3069283u ? 0 : 1;
}
C
export PKG_CONFIG_PATH="$T/prefix/lib/pkgconfig"
cc -std=c99 -o "$T/use-shared" "$T/use.c" $(pkg-config --cflags --libs ptlf) -lzstd
LD_LIBRARY_PATH="$T/prefix/lib" "$T/use-shared" | grep -q "PTLF_E_CHUNK_CRC 1"
cc -std=c99 -o "$T/use-static" "$T/use.c" $(pkg-config --cflags ptlf) "$T/prefix/lib/libptlf.a" -lzstd
"$T/use-static" | grep -q "PTLF_E_CHUNK_CRC 1"
"$T/prefix/bin/ptlf" --version | grep -q "container format 1.0"
echo "install: headers, libptlf.a, libptlf.so, ptlf.pc and the tool work from $T/prefix"
