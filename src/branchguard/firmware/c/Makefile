# The host edge and its check programs (docs/firmware.md). `make` builds bg_edge.
CC ?= cc
CFLAGS ?= -std=c99 -O3 -Wall -Wextra -pedantic
KERNELS = bg_kernels.c bg_model.c bg_model_data.c
# authenticated mode (docs/protocol.md section 6): bg_crypto.c on HACL* (hacl/README.md),
# compiled with its own flags (HACL* uses C99 plus unsigned __int128 where the target has it)
HACL_CFLAGS ?= -std=c99 -O2 -D_DEFAULT_SOURCE
HACL_INC = -Ihacl -Ihacl/karamel/include -Ihacl/karamel/krmllib/dist/minimal
CRYPTO = bg_crypto.o $(patsubst %.c,%.o,$(wildcard hacl/*.c))

all: bg_edge bg_run_frames bg_vectors

$(CRYPTO): %.o: %.c
	$(CC) $(HACL_CFLAGS) $(HACL_INC) -c -o $@ $<

bg_edge: bg_edge.c bg_protocol.c bg_cpx.c $(KERNELS) $(CRYPTO)
	$(CC) $(CFLAGS) -o $@ $^

bg_run_frames: bg_run_frames.c $(KERNELS)
	$(CC) $(CFLAGS) -o $@ $^

bg_vectors: bg_vectors.c bg_protocol.c $(CRYPTO)
	$(CC) $(CFLAGS) -o $@ $^

clean:
	rm -f bg_edge bg_run_frames bg_vectors $(CRYPTO)

.PHONY: all clean
