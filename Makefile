# slew: the README's two commands.
#   make run   - install what is missing, build, run the main job into out/
#   make test  - install what is missing, build twice (release, ASan+UBSan), run every test;
#                the release suite includes install.examples: the build installed into
#                build/stage and examples/c built against it (pkg-config, find_package)
# Debian packages are installed with apt-get (as root, or through sudo).

BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
SLEW       := $(BUILD)/slew

# What building and testing need. octave and python3-scipy: MAT-file
# interoperability tests; libslicot-dev: MB05OD matrix exponential for the
# exact zero-order hold; python3-mpmath: the reference generators in tests/ref.
DEBIAN_PACKAGES := build-essential cmake pkg-config python3 python3-scipy python3-mpmath \
	liblapacke-dev libopenblas-pthread-dev libinih-dev libjansson-dev \
	libmatio-dev libcmocka-dev libslicot-dev gnuplot-nox octave

.PHONY: all deps build build-asan run test test-release test-asan bench clean

all: build

deps:
	@missing=""; \
	for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "slew: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi; \
	  $$sudo apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DSLEW_WERROR=ON >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

build-asan: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DSLEW_WERROR=ON -DSLEW_SANITIZE=ON >/dev/null
	cmake --build $(ASAN_BUILD) -j $(JOBS)

run: build
	$(SLEW) report -o out/report

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-asan: build-asan
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

test: test-release test-asan

bench: build
	@for b in $(BUILD)/bench_*; do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
