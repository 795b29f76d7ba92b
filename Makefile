# rgbd_people_tracking: `make demo` and `make test` do all the setup on a fresh Debian 12 machine.
# The catkin workspace and the Python venv live outside the source tree (WS below).

SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -eo pipefail -c

SRC := $(CURDIR)
WS ?= $(HOME)/.cache/rgbd_people_tracking/ws-$(shell echo '$(SRC)' | md5sum | cut -c1-8)
VENV := $(WS)/venv
# Logs, pictures, rendered scenarios and benchmark tables: beside the workspace, never in the checkout.
ARTIFACTS ?= $(WS)/artifacts
JOBS ?= 2
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# ROS needs Debian's /usr/bin/python3: the venv is made from it (with its site packages), and the
# rospy scripts catkin generates run with the venv's python3 so they also see rosbags etc.
ROS_ENV = export PATH="$(VENV)/bin:/usr/bin:$$PATH"; source "$(WS)/devel/setup.bash"; \
          export RGBD_PT_ARTIFACTS="$(ARTIFACTS)"; export RGBD_PT_SHARED_DATA="$(SRC)/../shared/data"; \
          export RGBD_PT_WORKSPACE="$(WS)"; export PYTHONDONTWRITEBYTECODE=1

.PHONY: all deps build test lint unit demo bench clean help
all: build

help:
	@echo "make demo   install what is missing, build, run the tracking pipeline on a built-in scenario"
	@echo "make test   build and run every test (gtest, rostest, pytest, flake8); one summary at the end"
	@echo "make unit   the fast ROS-free Python unit tests alone (pytest -m unit), in seconds"
	@echo "make lint   flake8 on every Python file (setup.cfg)"
	@echo "make bench  detector / tracker / architecture benchmarks (markdown tables)"
	@echo "make clean  remove the workspace $(WS)"

deps: $(WS)/.apt-done $(VENV)/.requirements-done

$(WS)/.apt-done: dependencies/apt.txt
	@mkdir -p "$(WS)"
	missing=$$(grep -v '^#' dependencies/apt.txt | xargs -n1 | while read p; do \
	  dpkg-query -W -f='$${Status}\n' "$$p" 2>/dev/null | grep -q 'ok installed' || echo "$$p"; done)
	if [ -n "$$missing" ]; then
	  echo "Installing Debian packages: $$missing"
	  $(SUDO) apt-get update -qq
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing
	fi
	touch "$@"

$(VENV)/.requirements-done: dependencies/requirements-tooling.txt $(WS)/.apt-done
	@[ -x "$(VENV)/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$(VENV)"
	"$(VENV)/bin/pip" install -q --disable-pip-version-check -r dependencies/requirements-tooling.txt
	touch "$@"

build: deps
	@mkdir -p "$(WS)/src" "$(ARTIFACTS)"
	ln -sfn "$(SRC)" "$(WS)/src/rgbd_people_tracking"
	export PATH="$(VENV)/bin:/usr/bin:$$PATH"
	echo "Building in $(WS) (log: $(ARTIFACTS)/build.log)"
	cd "$(WS)" && catkin_make -j$(JOBS) -DPYTHON_EXECUTABLE="$(VENV)/bin/python3" -DCMAKE_BUILD_TYPE=Release \
	  -DCATKIN_ENABLE_TESTING=ON > "$(ARTIFACTS)/build.log" 2>&1 || \
	  { grep -E -B2 -A8 'error|Error' "$(ARTIFACTS)/build.log" | head -80; echo "catkin_make failed (see $(ARTIFACTS)/build.log)"; exit 1; }

test: build
	@$(ROS_ENV)
	mkdir -p "$(ARTIFACTS)"
	rm -rf "$(WS)/build/test_results"
	(cd "$(WS)" && catkin_make -j$(JOBS) tests) > "$(ARTIFACTS)/build-tests.log" 2>&1 || { tail -50 "$(ARTIFACTS)/build-tests.log"; exit 1; }
	# gtest + rostest and pytest side by side (TEST_STREAMS=1: one after the other), lint, one summary
	test/run_all_tests.sh "$(WS)" "$(ARTIFACTS)"

# Python style (setup.cfg [flake8]); `make test` runs it too and fails when it reports anything.
lint: deps
	@$(MAKE) --no-print-directory lint-only

.PHONY: lint-only
lint-only:
	@echo "flake8 (setup.cfg) and clang-format (.clang-format)"
	"$(VENV)/bin/python" -m flake8 && echo "flake8: no problems"
	find src include test \( -name '*.cpp' -o -name '*.h' \) -print0 | xargs -0 clang-format --dry-run --Werror && echo "clang-format: no problems"

unit: deps
	@export PATH="$(VENV)/bin:/usr/bin:$$PATH" PYTHONDONTWRITEBYTECODE=1
	python -m pytest -q -m unit -p no:cacheprovider test/python

demo: build
	@$(ROS_ENV)
	mkdir -p "$(ARTIFACTS)"
	rosrun rgbd_people_tracking demo

# Benchmarks print markdown tables (and keep them in $(ARTIFACTS)/bench); `make bench-detector` etc. run one.
BENCHES := bench-detector bench-tracker bench-render bench-accuracy bench-architecture
.PHONY: bench $(BENCHES)
bench: $(BENCHES)

bench-detector: build
	@$(ROS_ENV)
	mkdir -p "$(ARTIFACTS)/bench"
	rosrun rgbd_people_tracking benchmark_detector | tee "$(ARTIFACTS)/bench/detector.md"

bench-tracker: build
	@$(ROS_ENV)
	mkdir -p "$(ARTIFACTS)/bench"
	rosrun rgbd_people_tracking benchmark_tracker | tee "$(ARTIFACTS)/bench/tracker.md"

bench-render: build
	@$(ROS_ENV)
	mkdir -p "$(ARTIFACTS)/bench"
	python -m rgbd_people_tracking_tooling.harness.benchmark | tee "$(ARTIFACTS)/bench/render.md"

bench-accuracy: build
	@$(ROS_ENV)
	rosrun rgbd_people_tracking benchmark_accuracy

bench-architecture: build
	@$(ROS_ENV)
	rosrun rgbd_people_tracking benchmark_architecture

clean:
	@rm -rf "$(WS)"
