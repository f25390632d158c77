# slew: the README's two commands.
#   make run   - install what is missing, build, run the main job into out/
#   make test  - install what is missing, build twice (release, ASan+UBSan), run every test,
#                then the fuzz targets (clang, libFuzzer) on their corpus and for 20 s each;
#                the release suite includes install.examples: the build installed into
#                build/stage and examples/c built against it (pkg-config, find_package)
#   make fuzz  - the fuzz targets for FUZZ_SECONDS each (default 600)
# Debian packages are installed with apt-get (as root, or through sudo).

BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TARGETS := fuzz_system fuzz_params fuzz_cli
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)
SLEW       := $(BUILD)/slew

# What building and testing need. octave and python3-scipy: MAT-file
# interoperability tests; libslicot-dev: MB05OD matrix exponential for the
# exact zero-order hold; python3-mpmath: the reference generators in tests/ref.
# clang and libclang-rt-dev: libFuzzer and clang's sanitizers for fuzz/.
# libgsl-dev: Monte Carlo generators of slew sweep and the least squares
# (multifit_nlinear) of slew fit; libomp-dev: OpenMP for
# clang (the fuzz build; gcc brings its own libgomp). libsundials-dev: CVODE
# for slew sim's nonlinear events.
DEBIAN_PACKAGES := build-essential cmake pkg-config python3 python3-scipy python3-mpmath \
	liblapacke-dev libopenblas-pthread-dev libinih-dev libjansson-dev \
	libmatio-dev libcmocka-dev libslicot-dev gnuplot-nox octave octave-control \
	clang libclang-rt-dev libgsl-dev libomp-dev libsundials-dev

.PHONY: all deps build build-asan build-fuzz run test test-release test-asan test-fuzz \
	fuzz bench clean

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

# Fuzzing (fuzz/, README "Fuzzing"): each target first replays its committed
# corpus fuzz/corpus/TARGET (every finding stays fixed), then fuzzes. New
# inputs go to a scratch directory, never into the committed corpus, which
# is only read; a finding is written to $(FUZZ_BUILD)/findings/ and fails.
FUZZ_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
FUZZ_FLAGS := -timeout=10 -rss_limit_mb=2048 -print_final_stats=1

build-fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Release \
	  -DSLEW_FUZZ=ON >/dev/null
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)

# $(call fuzz_run,SECONDS): replay, then fuzz every target for SECONDS.
define fuzz_run
	@set -e; mkdir -p $(FUZZ_BUILD)/findings; \
	for t in $(FUZZ_TARGETS); do \
	  echo "== $$t: replaying fuzz/corpus/$$t"; \
	  $(FUZZ_ENV) $(FUZZ_BUILD)/fuzz/$$t $(FUZZ_FLAGS) -runs=0 \
	    -artifact_prefix=$(abspath $(FUZZ_BUILD))/findings/$$t- fuzz/corpus/$$t; \
	  echo "== $$t: fuzzing for $(1) s"; \
	  rm -rf $(FUZZ_BUILD)/scratch/$$t; mkdir -p $(FUZZ_BUILD)/scratch/$$t; \
	  $(FUZZ_ENV) $(FUZZ_BUILD)/fuzz/$$t $(FUZZ_FLAGS) -max_total_time=$(1) \
	    -artifact_prefix=$(abspath $(FUZZ_BUILD))/findings/$$t- \
	    $(FUZZ_BUILD)/scratch/$$t fuzz/corpus/$$t; \
	done
endef

test-fuzz: build-fuzz
	$(call fuzz_run,20)

fuzz: build-fuzz
	$(call fuzz_run,$(FUZZ_SECONDS))

test: test-release test-asan test-fuzz

bench: build
	@echo "== slew bench eigen"; $(BUILD)/slew bench eigen
	@for f in modal dense; do echo "== slew bench step --form $$f"; \
	  $(BUILD)/slew bench step --form $$f; done
	@echo "== slew bench locus"; $(BUILD)/slew bench locus
	@echo "== slew bench sim"; $(BUILD)/slew bench sim
	@for b in $(BUILD)/bench_*; do echo "== $$b"; $$b; done
	@echo "== bench/sweep.sh"; bench/sweep.sh $(BUILD)/slew

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
