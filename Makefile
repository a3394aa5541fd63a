# ptlf - top-level build.
#
#   make            runtime libraries, encoder library, the ptlf tool
#   make test       every test (installs missing Debian packages as root)
#   make demo       build the built-in scene and show it
#   make fuzz       time-limited libFuzzer campaign (FUZZ_SECONDS=600)
#   make install    PREFIX=/usr/local (libs, headers, pkg-config)
#
# The runtime builds on its own (like zstd's lib/decompress): nothing in
# runtime/ includes anything from encoder/.

CC      ?= cc
CLANG   ?= clang
PREFIX  ?= /usr/local
B       := build
PYTHON  ?= python3

RT_WARN   := -std=c99 -pedantic -Wall -Wextra -Wconversion -Werror
RT_CFLAGS := $(RT_WARN) -O3 -fPIC -Iruntime
# The encoder's folders are the acquisition pipeline's stages (README,
# "How it fits together"); every folder is on the include path, so files
# include each other by name ("writer.h").
ENC_DIRS  := encoder/common encoder/mesh encoder/render encoder/acquire \
             encoder/ptm encoder/container encoder/image encoder/model \
             encoder/rti
ENC_INC   := -Iruntime $(ENC_DIRS:%=-I%)
ENC_CFLAGS := -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O2 -g $(ENC_INC) -Iencoder/cli
ENC_LIBS  := -lzstd -llapacke -llapack -lpng -ljpeg -lgif -lm -ldraco -lcjson -lOSMesa -lstdc++ -lpthread

RT_SRC  := $(sort $(wildcard runtime/*.c))
RT_HDR  := $(wildcard runtime/*.h)
RT_OBJ  := $(RT_SRC:%.c=$(B)/%.o)
ENC_SRC := $(sort $(wildcard $(ENC_DIRS:%=%/*.c)))
ENC_OBJ := $(ENC_SRC:%.c=$(B)/%.o) $(patsubst %.cc,$(B)/%.o,$(sort $(wildcard $(ENC_DIRS:%=%/*.cc))))
CLI_SRC := $(sort $(wildcard encoder/cli/*.c))
CLI_OBJ := $(CLI_SRC:%.c=$(B)/%.o)
ENC_HDR := $(wildcard $(ENC_DIRS:%=%/*.h) encoder/cli/*.h)

.PHONY: all deps test demo fuzz install clean bench
all: $(B)/libptlf.a $(B)/libptlf.so $(B)/libptlf_encoder.a $(B)/ptlf

deps:
	@sh tools/deps.sh

$(B)/runtime/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(RT_CFLAGS) -c $< -o $@

$(B)/encoder/%.o: encoder/%.c $(RT_HDR) $(ENC_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(ENC_CFLAGS) -c $< -o $@

$(B)/encoder/%.o: encoder/%.cc $(RT_HDR) $(ENC_HDR)
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 -Wall -Wextra -Werror -O2 -g -I/usr/include/eigen3 $(ENC_INC) -c $< -o $@

$(B)/libptlf.a: $(RT_OBJ)
	rm -f $@ && ar rcs $@ $^

$(B)/libptlf.so: $(RT_OBJ)
	$(CC) -shared -Wl,-soname,libptlf.so.1 -o $@ $^ -lzstd

$(B)/libptlf_encoder.a: $(ENC_OBJ)
	rm -f $@ && ar rcs $@ $^

$(B)/ptlf: $(CLI_OBJ) $(B)/libptlf_encoder.a $(B)/libptlf.a
	$(CC) -o $@ $(CLI_OBJ) $(B)/libptlf_encoder.a $(B)/libptlf.a $(ENC_LIBS)

include tests/tests.mk
-include fuzz/fuzz.mk
-include fuzz/targets.mk
-include bench/bench.mk
-include bench/acquire.mk
-include cross/cross.mk
-include web/web.mk

demo: deps all $(B)/bench/img_compare web
	@sh tools/demo.sh

install: $(B)/libptlf.a $(B)/libptlf.so $(B)/ptlf
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(B)/libptlf.a $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(B)/libptlf.so $(DESTDIR)$(PREFIX)/lib/libptlf.so.1
	ln -sf libptlf.so.1 $(DESTDIR)$(PREFIX)/lib/libptlf.so
	install -m 644 runtime/ptlf.h $(DESTDIR)$(PREFIX)/include/
	install -m 755 $(B)/ptlf $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(shell sed -n 's/.*PTLF_LIBRARY_VERSION "\(.*\)"/\1/p' runtime/ptlf.h)|' \
	    tools/ptlf.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/ptlf.pc

clean:
	rm -rf $(B)
