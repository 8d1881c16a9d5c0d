# The two commands of the README. Both install the Debian packages first (idempotent), then build.
BUILD ?= build
JOBS ?= $(shell nproc)
SAMPLE := data/samples/restless

.PHONY: deps build demo test asan tsan memcheck fuzz consumer examples sample clean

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

# Every test (the fault campaign on two MPI ranks among them), the real-time modules' tests under valgrind,
# the threaded code under ThreadSanitizer, the unit and CLI tests under ASan + UBSan, the parsers under libFuzzer, then a tiny project and the
# examples built against the installed package (find_package(sonopath)), the examples run.
test: build
	cd $(BUILD) && ctest -j $(JOBS) --output-on-failure
	$(MAKE) memcheck
	$(MAKE) tsan
	$(MAKE) asan
	$(MAKE) fuzz
	$(MAKE) consumer
	$(MAKE) examples

# valgrind memcheck on the 1 kHz modules' tests: no uninitialised value, invalid access or leak on the real-time
# path. The two lock-free stress tests spin on each other, which valgrind's one-thread-at-a-time scheduling
# turns into minutes; ThreadSanitizer runs them (make tsan). The energy tank's model tests integrate 10⁷ steps
# of a 3-D model around the tank (minutes under valgrind); its own tests (EnergyTank.*) and every controller
# test run the tank here.
MEMCHECK := valgrind --tool=memcheck --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite -q
memcheck: build
	$(MEMCHECK) $(BUILD)/tests/navigation_tests --gtest_brief=1
	$(MEMCHECK) $(BUILD)/tests/system_tests --gtest_brief=1 --gtest_filter=ControlCycle.*:KinematicBackend.*
	$(MEMCHECK) $(BUILD)/tests/control_tests --gtest_brief=1 \
	  --gtest_filter=-SpscRing.TwoThreadsLoseNothingAndKeepOrder:LatestValueBuffer.ConcurrentReadsAreNeverTornAndNeverGoBack:EnergyTankModel.*
	@echo "memcheck: 0 errors in navigation_tests, the cycle in system_tests and control_tests"

# ASan + UBSan (clang, -O1: libFuzzer's advice, and a third of -O3's compile time for the Eigen-heavy files):
# one build of the whole tree, with the fuzzer's coverage in every library, serves both steps below.
SAN := $(BUILD)/asan
SAN_CONFIGURE := CC=clang CXX=clang++ cmake -S . -B $(SAN) -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_C_FLAGS_RELEASE=-O1 -DSONOPATH_SANITIZE=address,undefined \
  -DSONOPATH_BUILD_FUZZERS=ON -DSONOPATH_BUILD_BENCHMARKS=OFF

# Every unit test and every CLI test (the bad inputs) under ASan + UBSan. In the plain build only: the
# allocation-counting tests (they replace malloc, which the sanitizer owns) and the CLI test that runs two 20-s
# closed loops (> 15 min instrumented; Cli.SimulateShortScenarioIsSafe runs the closed loop here). Leaks that
# third-party libraries keep until exit are suppressed by tests/asan/lsan.supp.
asan: deps
	$(SAN_CONFIGURE)
	cmake --build $(SAN) -j $(JOBS) --target all
	cd $(SAN) && LSAN_OPTIONS=suppressions=$(CURDIR)/tests/asan/lsan.supp ctest -j $(JOBS) -L "unit|cli" \
	  -E Cli.SteadyScanFrameSteadiesTheScanningForce --output-on-failure

# libFuzzer in the same build: every target replays its regressions and fuzzes FUZZ_SECONDS from its seeds
# (tests/fuzz/run.sh, docs/testing.md).
FUZZ_SECONDS ?= 20
FUZZERS := calibration recording_yaml body_tracking depth_png pcd ply mkv trajectory config
fuzz: deps
	$(SAN_CONFIGURE)
	cmake --build $(SAN) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZERS))
	bash tests/fuzz/run.sh $(SAN) $(FUZZ_SECONDS) $(FUZZERS)

# ThreadSanitizer: the buffer and ring stress tests, then a 20-s `live` run of the whole threaded system
# (camera, perception, 1 kHz control, logger) built with -fsanitize=thread; any report fails it (exit 66) but
# those inside uninstrumented third-party libraries that tests/tsan/third_party.supp names.
TSAN_LIVE := $(BUILD)/tsan-live
tsan: deps
	cmake -S tests/tsan -B $(BUILD)/tsan -G Ninja
	cmake --build $(BUILD)/tsan
	cd $(BUILD)/tsan && ctest --output-on-failure
	cmake -S . -B $(TSAN_LIVE) -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" \
	  -DSONOPATH_SANITIZE=thread \
	  -DSONOPATH_BUILD_TESTS=OFF -DSONOPATH_BUILD_BENCHMARKS=OFF
	cmake --build $(TSAN_LIVE) -j $(JOBS) --target sonopath
	rm -rf $(TSAN_LIVE)/run
	TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 suppressions=$(CURDIR)/tests/tsan/third_party.supp" \
	  $(TSAN_LIVE)/apps/sonopath live \
	  --source sim --scenario approach_only --duration 20 --out $(TSAN_LIVE)/run
	@echo "ThreadSanitizer: 0 reports in the 20-s live run ($(TSAN_LIVE)/run/live_summary.json)"

# Two downstream projects against the installed package: one with perception and control, and one with control
# and navigation only, configured with PCL, OpenCV, CGAL and MuJoCo disabled — a find of any fails it.
NO_PERCEPTION_PACKAGES := -DCMAKE_DISABLE_FIND_PACKAGE_PCL=ON -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON
consumer:
	cmake --install $(BUILD) --prefix $(CURDIR)/$(BUILD)/install-test
	cmake -S tests/consumer -B $(BUILD)/consumer -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install-test
	cmake --build $(BUILD)/consumer
	$(BUILD)/consumer/sonopath_consumer $(CURDIR)/$(BUILD)/install-test/share/sonopath
	rm -rf $(BUILD)/consumer_control
	cmake -S tests/consumer_control -B $(BUILD)/consumer_control -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install-test $(NO_PERCEPTION_PACKAGES)
	cmake --build $(BUILD)/consumer_control
	$(BUILD)/consumer_control/sonopath_control_consumer $(CURDIR)/$(BUILD)/install-test/share/sonopath

# examples/ built against the installed package, as a user's own project would be, and run: the bundled
# sample processed from C++, 15 s of the perception → buffer → ControlCycle loop on the MuJoCo Panda, and the
# sample processed from Python with the installed package `sonopath` (Debian's python3).
EXAMPLES_SHARE := $(CURDIR)/$(BUILD)/install-test/share/sonopath
examples:
	cmake --install $(BUILD) --prefix $(CURDIR)/$(BUILD)/install-test
	cmake -S examples -B $(BUILD)/examples -G Ninja -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_PREFIX_PATH=$(CURDIR)/$(BUILD)/install-test
	cmake --build $(BUILD)/examples
	$(BUILD)/examples/01_process_recording $(SAMPLE) $(EXAMPLES_SHARE) $(BUILD)/examples/trajectory.json
	$(BUILD)/examples/02_control_loop $(EXAMPLES_SHARE) 15
	PYTHONPATH=$$(find $(BUILD)/install-test -type d -name dist-packages | head -n 1) \
	  /usr/bin/python3 examples/03_process_recording.py $(SAMPLE) $(BUILD)/examples/trajectories.png

# Regenerates the bundled sample (deterministic for the seed).
sample: build
	rm -rf $(SAMPLE)
	$(BUILD)/apps/sonopath synth --scenario restless --depth-mode NFOV_2X2BINNED --seed 7 --out $(SAMPLE)

clean:
	rm -rf $(BUILD) out
