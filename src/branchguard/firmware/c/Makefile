# The host edge and its check programs (docs/firmware.md). `make` builds bg_edge.
CC ?= cc
CFLAGS ?= -std=c99 -O3 -Wall -Wextra -pedantic
KERNELS = bg_kernels.c bg_model.c bg_model_data.c

all: bg_edge bg_run_frames bg_vectors

bg_edge: bg_edge.c bg_protocol.c bg_cpx.c $(KERNELS)
	$(CC) $(CFLAGS) -o $@ $^

bg_run_frames: bg_run_frames.c $(KERNELS)
	$(CC) $(CFLAGS) -o $@ $^

bg_vectors: bg_vectors.c bg_protocol.c
	$(CC) $(CFLAGS) -o $@ $^

clean:
	rm -f bg_edge bg_run_frames bg_vectors

.PHONY: all clean
