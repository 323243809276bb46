# radioslam: build, test, and the make-driven pipeline.
#
#   make run                          simulate the sample world and run both SLAM variants
#   make run WORLD=data/worlds/building.yaml
#   make run CAMPAIGN=/path/to/campaign OUT=out/mine   a recorded campaign (format per CONFIG)
#   make run CAMPAIGN=... LIDAR=0 TECHS=wifi           Radio SLAM only, WiFi only
#   make run LOG=../shared/datasets/carmen-corrected/intel-corrected.log.gz \
#     LOG_CONFIG=configs/carmen.yaml RADIO_WORLD=data/worlds/carmen-intel-radio.yaml
#                                     a real log with ground truth: rs-parse (LOG_CONFIG) ->
#                                     rs-synthesize (odometry drift + radio of RADIO_WORLD) -> run
#   make test                         build and run every test through ctest
#   make bench                        pose-graph, scan-matching and similarity benchmarks
#                                     -> docs/benchmarks.md
#   make results                      regenerate docs/results.md
#
# Every stage reads only its own config section (extracted by rs-config into
# $(OUT)/config/<section>.yaml, rewritten only when it changes), so editing one section
# re-runs only the stages downstream of it. Outputs are written atomically and
# .DELETE_ON_ERROR removes targets of failed recipes; `make -j` is safe.

SHELL := /bin/bash
.DELETE_ON_ERROR:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

BUILD ?= build
BIN := $(BUILD)/bin
JOBS ?= 2
CONFIG ?= configs/default.yaml
WORLD ?= data/worlds/small.yaml
CAMPAIGN ?=
# A real log to add synthesized sensors to (see the header), its parse config and radio world.
LOG ?=
LOG_CONFIG ?= configs/carmen.yaml
RADIO_WORLD ?=
ifneq ($(LOG),)
  OUT ?= out/$(basename $(basename $(notdir $(LOG))))
  CAMPAIGN_DIR := $(OUT)/campaign
else ifeq ($(CAMPAIGN),)
  OUT ?= out/$(basename $(notdir $(WORLD)))
  CAMPAIGN_DIR := $(OUT)/campaign
else
  OUT ?= out/$(notdir $(abspath $(CAMPAIGN)))
  CAMPAIGN_DIR := $(CAMPAIGN)
endif

.PHONY: all deps build test run pipeline radio lidar bench results clean format help
all: build

help:
	@sed -n '2,15p' Makefile

# ---- dependencies and build ----------------------------------------------------------
DEPS_STAMP := $(BUILD)/.deps-ok
$(DEPS_STAMP): scripts/install-deps.sh
	@mkdir -p $(BUILD)
	scripts/install-deps.sh
	@touch $@
deps: $(DEPS_STAMP)

$(BUILD)/CMakeCache.txt: CMakeLists.txt | $(DEPS_STAMP)
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 1500

bench: build
	scripts/bench.sh $(BIN) docs/benchmarks.md

format:
	clang-format -i $$(git ls-files '*.h' '*.cc' '*.cpp')

clean:
	rm -rf $(BUILD) out

# ---- the pipeline ----------------------------------------------------------------------
# `run` builds first, then runs the pipeline in a sub-make so the stage binaries exist.
run: build
	$(MAKE) --no-print-directory pipeline BUILD=$(BUILD) CONFIG=$(CONFIG) WORLD=$(WORLD) \
	  CAMPAIGN=$(CAMPAIGN) OUT=$(OUT) LIDAR=$(LIDAR) LOG=$(LOG) LOG_CONFIG=$(LOG_CONFIG) \
	  RADIO_WORLD=$(RADIO_WORLD)
	@scripts/summary.sh $(OUT)

results: build
	scripts/make-results.sh $(BUILD)

P := $(OUT)/parsed
R := $(OUT)/radio
L := $(OUT)/lidar
M := $(OUT)/map
C := $(OUT)/config
# Technologies to run Radio SLAM on (TECHS=wifi for logs without LTE).
TECHS ?= wifi lte

# LIDAR=0 runs Radio SLAM only (campaigns without a LiDAR, e.g. smartphone traces).
LIDAR ?= 1
ifeq ($(LIDAR),1)
  LIDAR_TRAJ := $(L)/traj_lidar.json
  pipeline: configs radio lidar $(OUT)/eval/metrics.json
else
  LIDAR_TRAJ :=
  pipeline: configs radio $(OUT)/eval/metrics.json
endif

# One-section config files; rs-config rewrites them only when their content changes.
SECTIONS := simulate synthesize parse train radio_loops optimize radio_map lidar_odometry \
  lidar_loops optimize_lidar rasterize evaluate
configs: $(foreach s,$(SECTIONS),$(C)/$(s).yaml)
.PHONY: configs
$(C)/%.yaml: $(CONFIG) $(BIN)/rs-config
	@mkdir -p $(C)
	$(BIN)/rs-config --in $(CONFIG) --section $* --out $@

ifneq ($(LOG),)
# The real log, parsed with its own config, then completed by rs-synthesize.
REAL := $(OUT)/real
REAL_FILES := $(addprefix $(REAL)/,ground_truth.json odometry.json fingerprints.json scans.json \
  scans.ply campaign.json)
$(REAL_FILES) &: $(LOG) $(LOG_CONFIG) $(BIN)/rs-parse
	$(BIN)/rs-parse --campaign $(LOG) --config $(LOG_CONFIG) --out $(REAL)
CAMPAIGN_FILES := $(addprefix $(CAMPAIGN_DIR)/,campaign.yaml odometry.csv wifi.csv lte.csv \
  lidar.txt ground_truth.csv synthesized.json)
$(CAMPAIGN_FILES) &: $(REAL_FILES) $(RADIO_WORLD) $(C)/synthesize.yaml $(BIN)/rs-synthesize
	$(BIN)/rs-synthesize --parsed-in $(REAL) $(if $(RADIO_WORLD),--radio-world $(RADIO_WORLD)) \
	  --config $(C)/synthesize.yaml --out $(CAMPAIGN_DIR)
else ifeq ($(CAMPAIGN),)
CAMPAIGN_FILES := $(addprefix $(CAMPAIGN_DIR)/,campaign.yaml odometry.csv wifi.csv lte.csv \
  lidar.txt ground_truth.csv walls.csv)
$(CAMPAIGN_FILES) &: $(WORLD) $(C)/simulate.yaml $(BIN)/rs-simulate
	$(BIN)/rs-simulate --world $(WORLD) --config $(C)/simulate.yaml --out $(CAMPAIGN_DIR)
else
CAMPAIGN_FILES := $(wildcard $(CAMPAIGN_DIR)/*)
endif

PARSED := $(addprefix $(P)/,odometry.json odometry.tum fingerprints.json scans.json scans.ply \
  campaign.json)
$(PARSED) &: $(CAMPAIGN_FILES) $(C)/parse.yaml $(BIN)/rs-parse
	$(BIN)/rs-parse --campaign $(CAMPAIGN_DIR) --config $(C)/parse.yaml --out $(P)

# Radio SLAM, once per technology. Every output is named here so that make treats none
# as intermediate: models, loops and config sections are kept, as the debugging surface.
radio: $(foreach t,$(TECHS),$(R)/model_$(t).json $(R)/loops_$(t).json $(R)/traj_$(t).json \
  $(R)/graph_$(t)_optimized.g2o $(R)/radio_map_$(t).json)

$(R)/model_%.json $(R)/model_%.png: $(P)/fingerprints.json $(P)/odometry.json $(C)/train.yaml \
    $(BIN)/rs-train
	$(BIN)/rs-train --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.json \
	  --technology $* --config $(C)/train.yaml --out $(R)/model_$*.json --plot $(R)/model_$*.png

$(R)/loops_%.json: $(P)/fingerprints.json $(P)/odometry.json $(R)/model_%.json \
    $(C)/radio_loops.yaml $(BIN)/rs-radio-loops
	$(BIN)/rs-radio-loops --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.json \
	  --model $(R)/model_$*.json --technology $* --config $(C)/radio_loops.yaml --out $@

$(R)/traj_%.json $(R)/traj_%.tum $(R)/graph_%.g2o $(R)/graph_%_optimized.g2o: \
    $(P)/odometry.json $(R)/loops_%.json $(C)/optimize.yaml $(BIN)/rs-optimize
	$(BIN)/rs-optimize --odometry $(P)/odometry.json --constraints $(R)/loops_$*.json \
	  --config $(C)/optimize.yaml --out $(R)/traj_$*.json --out-tum $(R)/traj_$*.tum \
	  --out-g2o $(R)/graph_$*.g2o --out-g2o-optimized $(R)/graph_$*_optimized.g2o

$(R)/radio_map_%.json $(R)/radio_map_%.csv: $(P)/fingerprints.json $(R)/traj_%.json \
    $(C)/radio_map.yaml $(BIN)/rs-radio-map
	$(BIN)/rs-radio-map --fingerprints $(P)/fingerprints.json --trajectory $(R)/traj_$*.json \
	  --technology $* --config $(C)/radio_map.yaml --out-json $(R)/radio_map_$*.json \
	  --out-csv $(R)/radio_map_$*.csv --plot-dir $(R)/radio_map_$*

# Radio+LiDAR SLAM, seeded by the WiFi SLAM trajectory.
lidar: $(L)/icp.json $(L)/loops_radio_seeded.json $(L)/traj_lidar_pass1.json \
  $(L)/loops_lidar.json $(L)/traj_lidar.json $(L)/graph_lidar_optimized.g2o $(M)/map.pgm

$(L)/icp.json $(L)/keyframes.json &: $(P)/scans.json $(P)/scans.ply $(P)/odometry.json \
    $(C)/lidar_odometry.yaml $(BIN)/rs-lidar-odometry
	$(BIN)/rs-lidar-odometry --scans $(P)/scans.json --points $(P)/scans.ply \
	  --odometry $(P)/odometry.json --config $(C)/lidar_odometry.yaml \
	  --out-constraints $(L)/icp.json --out-keyframes $(L)/keyframes.json

# One LiDAR loop search seeded by a trajectory: $(call LIDAR_LOOPS,output,seed trajectory).
define LIDAR_LOOPS
$(1): $(P)/scans.json $(P)/scans.ply $(L)/keyframes.json $(2) $(P)/odometry.json \
    $(C)/lidar_loops.yaml $(BIN)/rs-lidar-loops
	$(BIN)/rs-lidar-loops --scans $(P)/scans.json --points $(P)/scans.ply \
	  --keyframes $(L)/keyframes.json --trajectory $(2) \
	  --odometry $(P)/odometry.json --config $(C)/lidar_loops.yaml --out $(1)
endef
# One Radio+LiDAR optimisation of the ICP chain, LiDAR loops and (when optimize_lidar.sources
# lists them) the WiFi constraints: $(call OPTIMIZE_LIDAR,outputs,loops,initial,extra args).
define OPTIMIZE_LIDAR
$(1) &: $(P)/odometry.json $(L)/icp.json $(2) $(R)/loops_wifi.json $(3) \
    $(C)/optimize_lidar.yaml $(BIN)/rs-optimize
	$(BIN)/rs-optimize --section optimize_lidar --odometry $(P)/odometry.json \
	  --constraints $(L)/icp.json --constraints $(strip $(2)) \
	  --constraints $(R)/loops_wifi.json --initial $(strip $(3)) \
	  --config $(C)/optimize_lidar.yaml --out $(firstword $(1)) $(strip $(4))
endef

# Pass 1 (the paper's method): loop candidates where the WiFi SLAM trajectory says the robot
# came back; then the first Radio+LiDAR optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_radio_seeded.json,$(R)/traj_wifi.json))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar_pass1.json,$(L)/loops_radio_seeded.json,\
  $(R)/traj_wifi.json,))
# Pass 2: the same search seeded by the pass-1 trajectory, whose metre-level radio errors
# are gone, finds the revisits the radio trajectory placed too far apart; then the final
# optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar.json $(L)/traj_lidar.tum $(L)/graph_lidar.g2o \
  $(L)/graph_lidar_optimized.g2o,$(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json,\
  --out-tum $(L)/traj_lidar.tum --out-g2o $(L)/graph_lidar.g2o \
  --out-g2o-optimized $(L)/graph_lidar_optimized.g2o))

$(M)/map.pgm $(M)/map.yaml &: $(P)/scans.json $(P)/scans.ply $(L)/keyframes.json \
    $(L)/traj_lidar.json $(R)/traj_wifi.json $(P)/odometry.json $(C)/rasterize.yaml \
    $(BIN)/rs-rasterize
	$(BIN)/rs-rasterize --scans $(P)/scans.json --points $(P)/scans.ply \
	  --keyframes $(L)/keyframes.json --trajectory $(L)/traj_lidar.json \
	  --compare odometry=$(P)/odometry.json --compare radio=$(R)/traj_wifi.json \
	  $(if $(wildcard $(P)/walls.csv),--walls $(P)/walls.csv) \
	  --config $(C)/rasterize.yaml --out-dir $(M)

# Evaluation against ground truth (skipped with a message when the campaign has none).
$(OUT)/eval/metrics.json: $(P)/campaign.json $(P)/odometry.json \
    $(foreach t,$(TECHS),$(R)/traj_$(t).json) $(LIDAR_TRAJ) $(C)/evaluate.yaml \
    $(BIN)/rs-evaluate
	@if [ ! -f $(P)/ground_truth.json ]; then \
	  echo "evaluate: $(CAMPAIGN_DIR) has no ground truth; skipping"; exit 0; fi; \
	$(BIN)/rs-evaluate --ground-truth $(P)/ground_truth.json --campaign-summary $(P)/campaign.json \
	  --trajectory odometry=$(P)/odometry.json \
	  $(foreach t,$(TECHS),--trajectory $(t)=$(R)/traj_$(t).json) \
	  $(if $(LIDAR_TRAJ),--trajectory lidar=$(LIDAR_TRAJ)) \
	  $(if $(wildcard $(P)/walls.csv),--walls $(P)/walls.csv) \
	  --config $(C)/evaluate.yaml --out-metrics $@ --out-table $(OUT)/eval/table.md \
	  --out-plot $(OUT)/eval/overlay.png
