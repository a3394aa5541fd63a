#!/bin/sh
# cross_sizes.sh [--check] DIR - the runtime's size on constrained devices
# (issue 6), from the objects `make cross` builds under DIR (build/cross):
#
#  1. .text/.data/.bss per feature and per target, objects as compiled
#     (-Os, -DPTLF_NO_ZSTD; .text includes .rodata, as `size` counts it);
#  2. the Cortex-M4 and Cortex-M0 links with --gc-sections against libgcc
#     only (cross/link_main.c): per feature what a device really carries,
#     and every libgcc helper that got pulled in;
#  3. checks (--check makes a failed one fail the script): no .data/.bss in
#     any runtime object, no soft-float helper in the Cortex-M links, and
#     decode + relight + render in at most 12 KB of .text on Cortex-M4,
#     libgcc helpers included (what the device carries).
#
# Features: decode = container globals decode crc32c status arith; relight =
# relight; relight_modes = relight_modes; render = render render_depth
# render_rows; zstd frame check = zstd_frame (R28, linked by verify and by
# zstd decoding); zstd glue = zstd_glue; zstd hook = zstd_hook (empty here:
# PTLF_ZSTD_HOOK is 0 without zstd).
set -eu
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
D=${1:-build/cross}
TARGET_TEXT=12288
MODEL_TEXT=16384 # the viewer with every per-pixel feature of spec 1.1 §15
# (built -DPTLF_IMAGE_MODEL=0); the viewer with profile 4 too is reported
# (link_viewer_image) against IMAGE_TEXT
IMAGE_TEXT=23552 # measured 22288 when set (spec 1.2, branch p4rt)
# (Until the target was met this was a looser ceiling; now the target is
# the limit, so the argument repeats it.)
CEILING_TEXT=$TARGET_TEXT

exec python3 - "$D" "$check" "$TARGET_TEXT" "$CEILING_TEXT" "$MODEL_TEXT" "$IMAGE_TEXT" <<'EOF'
import os, re, subprocess, sys

D, check, target, ceiling = sys.argv[1], sys.argv[2] == "1", int(sys.argv[3]), int(sys.argv[4])
model_target = int(sys.argv[5])
image_target = int(sys.argv[6])
targets = [("cortex-m4", "arm-none-eabi-size"), ("cortex-m0", "arm-none-eabi-size"),
           ("aarch64", "aarch64-linux-gnu-size"), ("arm32", "arm-linux-gnueabihf-size"),
           ("ppc", "powerpc-linux-gnu-size")]
features = [("decode", ["container", "globals", "decode", "crc32c", "status", "arith"]),
            ("relight", ["relight"]), ("relight_modes", ["relight_modes"]),
            ("render", ["render", "render_depth", "render_rows"]),
            ("zstd frame check", ["zstd_frame"]),
            ("zstd glue", ["zstd_glue"]), ("zstd hook", ["zstd_hook"]),
            ("model (spec 1.1 §15)", ["relight_model", "model_check"]),
            ("image model (spec 1.2 §16)", ["relight_image", "image_check"])]
failures = []

def obj_sizes(t, size_tool):
    out = {}
    rt = os.path.join(D, t, "rt")
    for f in sorted(os.listdir(rt)):
        if f.endswith(".o"):
            line = subprocess.run([size_tool, os.path.join(rt, f)], check=True,
                                  capture_output=True, text=True).stdout.splitlines()[1].split()
            out[f[:-2]] = tuple(int(x) for x in line[:3])
    return out

def fmt(v):
    return "%d/%d/%d" % v

def add(a, b):
    return tuple(x + y for x, y in zip(a, b))

print("runtime size per feature: .text/.data/.bss bytes, objects as compiled (-Os, -DPTLF_NO_ZSTD)")
sizes = {}
for t, tool in targets:
    sizes[t] = obj_sizes(t, tool)
hdr = "%-22s" % "feature" + "".join("%17s" % t for t, _ in targets)
print(hdr)
for name, objs in features + [("decode+relight+render", ["container", "globals", "decode", "crc32c", "status", "arith", "relight", "render",
                                                          "render_depth", "render_rows"]),
                              ("all", None)]:
    row = "%-22s" % name
    for t, _ in targets:
        tot = (0, 0, 0)
        for o, v in sizes[t].items():
            if objs is None or o in objs:
                tot = add(tot, v)
        row += "%17s" % fmt(tot)
    print(row)
for t, _ in targets:
    for o, v in sizes[t].items():
        if v[1] or v[2]:
            failures.append("%s: %s.o has .data/.bss %d/%d" % (t, o, v[1], v[2]))

# Linked sizes from the map files: input sections kept after --gc-sections.
sec_re = re.compile(r"^ (\.\S+|COMMON)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)$")
cont_re = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)$")

def map_sizes(path):
    """{unit: [text, data, bss]} of the sections kept in the link."""
    units = {}
    started = False
    pending = None
    for line in open(path):
        if not started:
            started = line.startswith("Linker script and memory map")
            continue
        m = sec_re.match(line)
        if m:
            sec, size, src = m.group(1), int(m.group(3), 16), m.group(4)
        else:
            m2 = cont_re.match(line) if pending else None
            if m2:
                sec, size, src = pending, int(m2.group(2), 16), m2.group(3)
            else:
                pending = line.strip() if re.match(r"^ \.\S+$", line.rstrip()) else None
                continue
        pending = None
        if size == 0 or sec.startswith((".debug", ".comment", ".ARM.attributes")):
            continue
        lib = re.match(r".*/(lib[^/(]+\.a)\(([^)]+)\)$", src)
        unit = "%s(%s)" % (lib.group(1), lib.group(2)) if lib else os.path.basename(src)[:-2]
        k = 0 if sec.startswith((".text", ".rodata", ".ARM.exidx", ".ARM.extab")) else \
            1 if sec.startswith(".data") else 2 if sec.startswith((".bss", "COMMON")) else None
        if k is None:
            continue
        units.setdefault(unit, [0, 0, 0])[k] += size
    return units

softfloat = re.compile(r"^(__aeabi_[fd]|__aeabi_u?l?[i]?2[fd]|__aeabi_[ui]l?2[fd]|"
                       r"__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f[23]$|"
                       r"__float|__fix|__extend[sd]f|__trunc[dt]f|__pow[isd]f)")
print()
print("linked with --gc-sections against libgcc only (cross/link_main.c): .text/.data/.bss")
for t in ("cortex-m4", "cortex-m0"):
    for kind in ("viewer", "full"):
        elf = os.path.join(D, t, "link_%s.elf" % kind)
        units = map_sizes(elf[:-4] + ".map")
        print("%s, %s (%s):" % (t, kind, "decode+relight+render as a viewer calls them" if kind == "viewer"
                                 else "every public function"))
        feat_tot = {}
        for name, objs in features:
            tot = (0, 0, 0)
            for o in objs:
                tot = add(tot, tuple(units.get(o, (0, 0, 0))))
            feat_tot[name] = tot
            print("  %-20s %s" % (name, fmt(tot)))
        helpers = sorted((u, v) for u, v in units.items() if u.startswith("lib"))
        hsum = (0, 0, 0)
        for u, v in helpers:
            hsum = add(hsum, tuple(v))
        print("  %-20s %s: %s" % ("libgcc", fmt(hsum), ", ".join("%s %d" % (u.split("(")[1][:-1], v[0]) for u, v in helpers)))
        drr = add(add(feat_tot["decode"], feat_tot["relight"]), feat_tot["render"])
        print("  %-20s %s (%.1f KB), +libgcc %d" % ("decode+relight+render", fmt(drr), drr[0] / 1024.0, drr[0] + hsum[0]))
        nm = subprocess.run(["arm-none-eabi-nm", elf], check=True, capture_output=True, text=True).stdout
        syms = sorted({l.split()[-1] for l in nm.splitlines() if l.split() and l.split()[-1].startswith("__")})
        sf = [s for s in syms if softfloat.match(s)]
        if sf:
            failures.append("%s %s: soft-float helpers linked: %s" % (t, kind, " ".join(sf)))
        if t == "cortex-m4" and kind == "viewer":
            m4_drr = drr
            m4_total = drr[0] + hsum[0]
            m4_helpers = [s for s in syms if not s.startswith(("__bss", "__data", "__end", "__exidx"))]
print()
print("checks:")
print("  runtime objects: .data and .bss zero on every target: %s" %
      ("no" if any("data/.bss" in f for f in failures) else "yes"))
print("  no soft-float helper in the Cortex-M4/M0 links (nm): %s" %
      ("no" if any("soft-float" in f for f in failures) else "yes"))
print("  Cortex-M4 helpers linked: %s" % " ".join(m4_helpers))
over = m4_total - target
if over <= 0:
    print("  Cortex-M4 decode+relight+render .text %d with libgcc <= %d: met" % (m4_total, target))
else:
    print("  Cortex-M4 decode+relight+render .text %d (%d with libgcc) > %d: MISSED by %d bytes"
          % (m4_drr[0], m4_total, target, over))
    if m4_total > ceiling:
        failures.append("Cortex-M4 decode+relight+render .text %d with libgcc above %d" % (m4_total, ceiling))
# The viewer with the per-pixel model of spec 1.1 §15 compiled in and called.
mu = map_sizes(os.path.join(D, "cortex-m4", "link_viewer_model.map"))
mtot = sum(v[0] for v in mu.values())
print("  Cortex-M4 viewer + model relight (spec 1.1 §15) .text %d with libgcc <= %d: %s"
      % (mtot, model_target, "met" if mtot <= model_target else "MISSED"))
if mtot > model_target:
    failures.append("Cortex-M4 viewer with the model relight: .text %d above %d" % (mtot, model_target))
# The same viewer with profile 4 (spec 1.2 §16) compiled in as well.
iu = map_sizes(os.path.join(D, "cortex-m4", "link_viewer_image.map"))
itot = sum(v[0] for v in iu.values())
print("  Cortex-M4 viewer + model + image model (spec 1.2 §16) .text %d with libgcc <= %d: %s"
      % (itot, image_target, "met" if itot <= image_target else "MISSED"))
if itot > image_target:
    failures.append("Cortex-M4 viewer with the image model: .text %d above %d" % (itot, image_target))
# The largest functions, to say where the bytes are.
nm = subprocess.run(["arm-none-eabi-nm", "-S", "--size-sort", os.path.join(D, "cortex-m4", "link_viewer.elf")],
                    check=True, capture_output=True, text=True).stdout.splitlines()
big = [l.split() for l in nm if len(l.split()) == 4 and l.split()[2] in "tTrR"][-6:]
print("  largest in the Cortex-M4 viewer link: " +
      ", ".join("%s %d" % (b[3], int(b[1], 16)) for b in reversed(big)))
for f in failures:
    print("FAIL: " + f)
if check and failures:
    sys.exit(1)
EOF
