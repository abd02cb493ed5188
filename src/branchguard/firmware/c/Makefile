# The host edge and its check programs (docs/firmware.md). `make` builds bg_edge.
CC ?= cc
CFLAGS ?= -std=c99 -O3 -Wall -Wextra -pedantic
# the kernels and the model (bg_model_data.c holds the weights: the longest compile) are
# compiled once and linked into each program
KERNELS = bg_kernels.o bg_model.o bg_model_data.o
# authenticated mode (docs/protocol.md section 6): bg_crypto.c on HACL* (hacl/README.md),
# compiled with its own flags (HACL* uses C99 plus unsigned __int128 where the target has it)
HACL_CFLAGS ?= -std=c99 -O2 -D_DEFAULT_SOURCE
HACL_INC = -Ihacl -Ihacl/karamel/include -Ihacl/karamel/krmllib/dist/minimal
CRYPTO = bg_crypto.o $(patsubst %.c,%.o,$(wildcard hacl/*.c))

all: bg_edge bg_run_frames bg_vectors

$(CRYPTO): %.o: %.c
	$(CC) $(HACL_CFLAGS) $(HACL_INC) -c -o $@ $<

$(KERNELS): %.o: %.c
	$(CC) $(CFLAGS) -c -o $@ $<

bg_edge: bg_edge.c bg_protocol.c bg_cpx.c $(KERNELS) $(CRYPTO)
	$(CC) $(CFLAGS) -o $@ $^

bg_run_frames: bg_run_frames.c $(KERNELS)
	$(CC) $(CFLAGS) -o $@ $^

bg_vectors: bg_vectors.c bg_protocol.c $(CRYPTO)
	$(CC) $(CFLAGS) -o $@ $^

clean:
	rm -f bg_edge bg_run_frames bg_vectors $(CRYPTO) $(KERNELS)

.PHONY: all clean
