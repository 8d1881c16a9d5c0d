# The two commands of the README. Both install the Debian packages first (idempotent), then build.
BUILD ?= build
JOBS ?= $(shell nproc)
SAMPLE := data/samples/restless

.PHONY: deps build demo test tsan consumer sample clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

# The main job on the bundled sample: trajectory.json, summary.json and the three PNGs in out/demo; then the
# paper's experiment in the closed loop (≈ 5 min): out/demo/simulate/{log.csv,summary.json,timeline.png,snapshots.png}.
demo: build
	$(BUILD)/apps/sonopath process $(SAMPLE) --out out/demo
	$(BUILD)/apps/sonopath evaluate out/demo --truth $(SAMPLE)/ground_truth.json
	$(BUILD)/apps/sonopath simulate --scenario carotid_restless --out out/demo/simulate

# Every test, the wait-free buffer under ThreadSanitizer, then a tiny project built against the installed
# package (find_package(sonopath)).
test: build
	cd $(BUILD) && ctest -j $(JOBS) --output-on-failure
	$(MAKE) tsan
	$(MAKE) consumer

tsan: deps
	cmake -S tests/tsan -B $(BUILD)/tsan -G Ninja
	cmake --build $(BUILD)/tsan
	cd $(BUILD)/tsan && ctest --output-on-failure

consumer:
	cmake --install $(BUILD) --prefix $(CURDIR)/$(BUILD)/install-test
	cmake -S tests/consumer -B $(BUILD)/consumer -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install-test
	cmake --build $(BUILD)/consumer
	$(BUILD)/consumer/sonopath_consumer $(CURDIR)/$(BUILD)/install-test/share/sonopath

# Regenerates the bundled sample (deterministic for the seed).
sample: build
	rm -rf $(SAMPLE)
	$(BUILD)/apps/sonopath synth --scenario restless --depth-mode NFOV_2X2BINNED --seed 7 --out $(SAMPLE)

clean:
	rm -rf $(BUILD) out
