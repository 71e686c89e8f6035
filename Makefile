# cubesat_adcs: `make run` (set up, build, run the default mission) and `make test`.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
WS := $(ROOT)/catkin_ws
# Debian's ROS tools need Debian's python3 (a pyenv python3 on PATH lacks catkin_pkg).
export PATH := /usr/bin:$(PATH)
PY := /usr/bin/python3
JOBS ?= 2
CATKIN_MAKE := cd $(WS) && catkin_make -DPYTHON_EXECUTABLE=$(PY) -DCMAKE_BUILD_TYPE=Release -j$(JOBS)
DEVEL := $(WS)/devel/lib/cubesat_adcs

.PHONY: all setup build run campaign test test-setup lint bench docs format clean hil-net

all: build

setup:
	@$(ROOT)/scripts/setup

build: setup
	@echo "build: catkin_make in $(WS)"
	@$(CATKIN_MAKE) > $(WS)/build.log 2>&1 || { tail -n 60 $(WS)/build.log; echo "build failed (full log: $(WS)/build.log)"; exit 1; }
	@# On the first build of a clean clone, CMake ran before the generated Python messages
	@# existed, so the test environment lacks them on PYTHONPATH: configure once more.
	@if grep -q "^export PYTHONPATH=''" $(WS)/build/catkin_generated/setup_cached.sh; then \
	  $(CATKIN_MAKE) --force-cmake >> $(WS)/build.log 2>&1 || { tail -n 60 $(WS)/build.log; exit 1; }; \
	fi
	@echo "build: ok"

# make passes SIGTERM on to a recipe but not SIGINT or SIGHUP, and nothing when it is killed:
# run_default watches make (ADCS_WATCH_PID) and dies with it (pdeathsig), so any of these stops
# the mission cleanly (scripts/run_default, "Stopping").
run: build
	@ADCS_WATCH_PID=$$PPID setpriv --pdeathsig TERM $(ROOT)/scripts/run_default

# The default Monte Carlo campaign (config/campaigns/default.yaml): RUNS dispersed missions in
# CAMPAIGN_DIR on a local process pool (WORKERS), then its report. A new run of the target
# continues the campaign in CAMPAIGN_DIR up to RUNS (--resume; refused after a rebuild of
# adcs_sim, so runs never mix builds); delete the directory to start again.
RUNS ?= 100
WORKERS ?= $(JOBS)
CAMPAIGN_DIR ?= $(ROOT)/runs/campaign_default
campaign: build
	@source $(WS)/devel/setup.bash && $(PY) $(ROOT)/scripts/adcs_campaign run \
	  --spec $(ROOT)/config/campaigns/default.yaml --runs $(RUNS) --workers $(WORKERS) \
	  --out $(CAMPAIGN_DIR) $$([ -e $(CAMPAIGN_DIR)/campaign.sqlite ] && echo --resume)

lint: setup
	@cd $(WS)/src/cubesat_adcs && catkin_lint --strict -W2 . 2>&1 | grep -v -e 'rosdep database' -e 'unknown dependencies will be ignored'
	@# Google style, 100 columns (.clang-format); `make format` rewrites the files.
	@cd $(ROOT) && clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.h') || { echo "lint: clang-format differs (run make format)"; exit 1; }
	@echo "lint: clang-format clean"

test: test-setup build lint
	@rm -rf $(WS)/build/test_results
	@$(CATKIN_MAKE) run_tests > $(WS)/test.log 2>&1 || { tail -n 80 $(WS)/test.log; echo "run_tests failed (full log: $(WS)/test.log)"; exit 1; }
	@grep -E '^\[ *(RUN|  FAILED|  PASSED) *\]|^\[ *FAILED|tests? from .* ran' $(WS)/test.log | grep -v '^\[ RUN' | tail -n 40 || true
	@catkin_test_results --verbose $(WS)/build/test_results | tail -n 40; \
	 catkin_test_results $(WS)/build/test_results > /dev/null

# scripts/setup against stand-in dpkg-query/apt-get: no root, no network (CI has every package
# installed, so only this test sees a broken install step).
test-setup:
	@$(ROOT)/test/scripts/test_setup.sh > $(WS)/test_setup.log 2>&1 || { cat $(WS)/test_setup.log; exit 1; }
	@echo "test-setup: $$(tail -n 1 $(WS)/test_setup.log)"

bench: build
	@$(CATKIN_MAKE) adcs_bench > $(WS)/bench_build.log 2>&1 || { tail -n 40 $(WS)/bench_build.log; exit 1; }
	@$(WS)/devel/lib/cubesat_adcs/adcs_bench --benchmark_counters_tabular=true
	@$(ROOT)/scripts/bench

# The HIL bench over a network (README "Hardware in the loop"; root): scripts/hil_net runs
# sim.launch and fsw.launch in two network namespaces, the cases into catkin_ws/hil_net.json.
hil-net: build
	@$(CATKIN_MAKE) test_graph_matches_sim > $(WS)/hil_net_build.log 2>&1 || { tail -n 40 $(WS)/hil_net_build.log; exit 1; }
	@$(PY) $(ROOT)/scripts/hil_net

# Regenerate docs/modes.dot from the mode machine's tables (test_mode_machine checks it).
docs: build
	@$(DEVEL)/adcs_sim --modes-dot > $(ROOT)/docs/modes.dot
	@echo "docs: docs/modes.dot regenerated"

format:
	@cd $(ROOT) && clang-format -i $$(git ls-files '*.cpp' '*.h')

clean:
	rm -rf $(WS)/build $(WS)/devel
