#!/bin/sh
# stack_report.sh [--check | --viewer] DIR - worst-case stack of every public
# entry point of the runtime on Cortex-M4, from the objects `make cross`
# builds in DIR (build/cross/cortex-m4):
#
#  - each function's frame from gcc's -fstack-usage (.su files);
#  - the call graph from gcc's -fcallgraph-info (.ci files), after
#    inlining, as compiled;
#  - libgcc helpers (64-bit division) and memcpy/memset from the
#    disassembly of the bare-metal link DIR/link_full.elf (their prologue
#    pushes and sp adjustments, and their calls);
#  - the read callback of ptlf_open_reader is the caller's code: counted as
#    0 and marked "+ callback".
#
# Worst case = the deepest path, frames summed; recursion and dynamic
# (unbounded) frames are reported as failures. The target is 1 KB per entry
# point (--check fails the script above it). --viewer prints only two
# numbers, for ram_report: the worst case over the entry points a
# memory-mapped viewer calls (open_memory, get_info, render_init,
# render_set_view, render_rows), and over those of a relighter (open_memory,
# get_camera, decode_camera, relight_prepare, relight_rows).
#
# --host [--check] DIR does the same for the objects of this machine's own
# build (x86-64 -O3, zstd glue in: `make stack-report-host`), where the
# frames are larger (64-bit pointers, SIMD spills, 32-byte alignment):
# target 3 KB per entry point. The C library (memcpy, memset) and libzstd
# are not this code's: they are counted as 0 and listed.
set -eu
mode=table
host=0
case "${1:-}" in --host) host=1; shift ;; esac
case "${1:-}" in --check) mode=check; shift ;; --viewer) mode=viewer; shift ;; esac
D=${1:-build/cross/cortex-m4}
LIMIT=1024
[ "$host" = 1 ] && LIMIT=3072

exec python3 - "$D" "$mode" "$LIMIT" "$host" <<'EOF'
import glob, os, re, subprocess, sys

D, mode, limit, host = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1"
frame, edges, dynamic, su_frame = {}, {}, set(), {}

# .su: "file:line:col:name<TAB>bytes<TAB>static|dynamic|dynamic,bounded"
for su in glob.glob(os.path.join(D, "rt", "*.su")):
    for line in open(su):
        loc, size, kind = line.rstrip("\n").split("\t")
        name = loc.split(":")[-1]
        su_frame.setdefault(name, set()).add(int(size))
        if kind == "dynamic":
            dynamic.add(name)

# .ci: nodes titled "file:name" (static) or "name" (external linkage); a
# node defined in this file carries its frame, as in the .su file.
node_re = re.compile(r'^node: \{ title: "([^"]+)" label: "[^"]*?(?:\\n(\d+) bytes \((\w[\w,]*)\))?"')
edge_re = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
for ci in glob.glob(os.path.join(D, "rt", "*.ci")):
    for line in open(ci):
        m = node_re.match(line)
        if m:
            if m.group(2) is not None:
                frame[m.group(1)] = int(m.group(2))
            continue
        m = edge_re.match(line)
        if m:
            edges.setdefault(m.group(1), set()).add(m.group(2))
su_mismatch = [t for t in frame
               if frame[t] not in su_frame.get(re.sub(r"\.\d+$", "", t.split(":")[-1]), set())]

def short(t):
    return t.split(":")[-1]

# Helpers outside the runtime: from the disassembly of the bare-metal link.
elf = os.path.join(D, "link_full.elf")
dis = "" if host else subprocess.run(["arm-none-eabi-objdump", "-d", elf], check=True,
                                     capture_output=True, text=True).stdout
func = None
ext_frame, ext_edges = {}, {}
outside = set()
for line in dis.splitlines():
    m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
    if m:
        func = m.group(1)
        ext_frame[func] = 0
        ext_edges[func] = set()
        continue
    if func is None or "\t" not in line:
        continue
    ins = line.split("\t", 2)[-1]
    m = re.match(r"^(push|stmdb(?:\.w)?\s+sp!,)\s*\{([^}]*)\}", ins.replace("\t", " "))
    if m:
        ext_frame[func] += 4 * len(m.group(2).split(","))
    m = re.match(r"^strd\s+\S+,\s*\S+,\s*\[sp,\s*#-(\d+)\]!", ins.replace("\t", " "))
    if m:
        ext_frame[func] += int(m.group(1))
    m = re.match(r"^sub(?:\.w)?\s+sp,\s*(?:sp,\s*)?#(\d+)", ins.replace("\t", " "))
    if m:
        ext_frame[func] += int(m.group(1))
    m = re.match(r"^(bl|b\.w|b)\s+[0-9a-f]+ <([^+>]+)>", ins.replace("\t", " "))
    if m and m.group(2) != func:
        ext_edges[func].add(m.group(2))

def node_frame(t):
    if t in frame:
        return frame[t]
    if t in ext_frame:
        return ext_frame[t]
    return 0

# gcc's call graph also names libgcc helpers whose calls were optimised
# away (the object keeps an undefined symbol, with no relocation against
# it); a helper absent from the --gc-sections link is called by nothing.
unlinked = sorted({c for cs in edges.values() for c in cs
                   if c.startswith("__") and c != "__indirect_call"
                   and c not in frame and c not in ext_frame})

def callees(t):
    if t in edges:
        return edges[t] - set(unlinked)
    if t not in frame and t in ext_edges:
        return ext_edges[t]
    return set()

memo = {}
problems = []
def worst(t, stack=()):
    """(bytes, path, uses_callback) of the deepest path from t."""
    if t in stack:
        problems.append("recursion: " + " -> ".join(short(s) for s in stack + (t,)))
        return (0, [], False)
    if t in memo:
        return memo[t]
    best = (0, [], False)
    cb = False
    for c in sorted(callees(t)):
        if c == "__indirect_call":
            cb = True
            continue
        w = worst(c, stack + (t,))
        cb = cb or w[2]
        if w[0] > best[0]:
            best = w
    if short(t) in dynamic:
        problems.append("dynamic stack in " + short(t))
    if t not in frame and t not in ext_frame and t != "__indirect_call":
        if host and ":" not in t and not t.startswith("ptlf_"):
            outside.add(t)
        else:
            problems.append("no stack data for " + t)
    r = (node_frame(t) + best[0], [t] + best[1], cb)
    memo[t] = r
    return r

# The public entry points: the functions ptlf.h declares.
hdr = open("runtime/ptlf.h").read()
entries = re.findall(r"^(?:const char \*|void |size_t |uint32_t |ptlf_status )\s*(ptlf_\w+)\(", hdr, re.M)
viewer = ["ptlf_open_memory", "ptlf_get_info", "ptlf_render_init", "ptlf_render_set_view", "ptlf_render_rows"]
relighter = ["ptlf_open_memory", "ptlf_get_camera", "ptlf_decode_camera", "ptlf_relight_prepare", "ptlf_relight_rows"]

res = {e: worst(e) for e in entries if e in frame or e in edges}
missing = [e for e in entries if e not in res]
if mode == "viewer":
    print(max(res[e][0] for e in viewer), max(res[e][0] for e in relighter))
    sys.exit(0)

print("worst-case stack per entry point, %s (frames from -fstack-usage, calls from -fcallgraph-info)"
      % ("this machine's build, -O3" if host else "Cortex-M4 -Os"))
print("%-26s %6s  %s" % ("entry point", "bytes", "deepest path (own frame first)"))
over = []
for e in entries:
    if e not in res:
        continue
    b, path, cb = res[e]
    p = " > ".join("%s %d" % (short(f), node_frame(f)) for f in path)
    print("%-26s %6d  %s%s" % (e, b, p, "  + read callback" if cb else ""))
    if b > limit:
        over.append("%s %d" % (e, b))
worst_e = max(res, key=lambda e: res[e][0])
print("largest: %s %d bytes (target %d each): %s" % (worst_e, res[worst_e][0], limit,
      "met" if not over else "MISSED: " + ", ".join(over)))
if host:
    print("outside the runtime, counted as 0: " + (" ".join(sorted(outside)) or "none"))
else:
    print("memcpy/memset: the byte loops of cross/link_main.c; a C library's may take more")
if unlinked:
    print("named in the call graph but not in the link (never called): " + " ".join(unlinked))
print("recursion: %s" % ("none" if not any(p.startswith("recursion") for p in problems) else "FOUND"))
for p in sorted(set(problems)):
    print("FAIL: " + p)
for e in missing:
    print("FAIL: no call-graph data for " + e)
for t in su_mismatch:
    print("FAIL: .ci and .su frames differ for " + t)
    problems.append(t)
if mode == "check" and (over or problems or missing):
    sys.exit(1)
EOF
