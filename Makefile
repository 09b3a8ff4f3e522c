# The two commands of the README: `make demo` (the main job) and `make test` (the whole suite).
# Both depend on `make setup`, which is idempotent and takes seconds when nothing is missing.
.PHONY: setup demo demo-two-hosts test test-unit test-ros bench figures clean
SHELL := /bin/bash

setup:
	@bash scripts/setup.sh

demo: setup
	@bin/ws-env bash scripts/run-demo.sh

# the demo with the camera and the robot as two hosts (two network namespaces, needs root)
demo-two-hosts: setup
	@bin/ws-env bash scripts/run-demo-two-hosts.sh $(TWO_HOSTS_ARGS)

test: setup
	@bin/ws-env bash scripts/run-tests.sh

test-unit: setup
	@bin/ws-env bash scripts/run-tests.sh --unit

test-ros: setup
	@bin/ws-env bash scripts/run-tests.sh --ros

# every figure the README quotes, rerun on this machine into out/figures/ (summary.md);
# a benchmark run, not a test: FIGURES_ARGS=--quick for a short check, --images for the pictures
figures: setup
	@bin/ws-env python scripts/figures.py $(FIGURES_ARGS)

bench: figures

clean:
	rm -rf build devel .setup out
