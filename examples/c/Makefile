# Builds the two examples against an installed slew, found by pkg-config.
# slew installed under a prefix pkg-config does not search, e.g. with
# `cmake --install build --prefix $HOME/.local`:
#   make PKG_CONFIG_PATH=$HOME/.local/lib/pkgconfig
# and run with LD_LIBRARY_PATH=$HOME/.local/lib. From another directory:
#   make -f path/to/examples/c/Makefile VPATH=path/to/examples/c
CFLAGS ?= -O2 -Wall -Wextra
PKG_CONFIG ?= pkg-config

all: beam_modes step_response

# The numerics only: libslew (LAPACK, SLICOT).
beam_modes: beam_modes.c
	$(CC) $(CFLAGS) -o $@ $< $$($(PKG_CONFIG) --cflags --libs slew)

# Reads a system file: libslew_io (inih, matio) on top of libslew.
step_response: step_response.c
	$(CC) $(CFLAGS) -o $@ $< $$($(PKG_CONFIG) --cflags --libs slew_io)

clean:
	rm -f beam_modes step_response

.PHONY: all clean
