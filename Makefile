# radioslam: build, test, and the make-driven pipeline.
#
#   make run                          simulate the sample world and run both SLAM variants
#   make run WORLD=data/worlds/building.yaml
#   make run CAMPAIGN=/path/to/campaign OUT=out/mine   a recorded campaign (format per CONFIG)
#   make run CAMPAIGN=... LIDAR=0 TECHS=wifi           Radio SLAM only, WiFi only
#   make run CAMPAIGN=... RADIO=0     odometry + LiDAR SLAM only (no radio; also with LOG=)
#   make run LOG=../shared/datasets/carmen-corrected/intel-corrected.log.gz \
#     LOG_CONFIG=configs/carmen.yaml RADIO_WORLD=data/worlds/carmen-intel-radio.yaml
#                                     a real log with ground truth: rs-parse (LOG_CONFIG) ->
#                                     rs-synthesize (odometry drift + radio of RADIO_WORLD) -> run
#   make test                         build and run every test through ctest
#   make bench                        scan-matching and similarity benchmarks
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
	@for b in $(BIN)/*_benchmark; do echo "== $$b"; $$b --benchmark_repetitions=5 \
	  --benchmark_report_aggregates_only=true || exit 1; done

format:
	clang-format -i $$(git ls-files '*.h' '*.cc' '*.cpp')

clean:
	rm -rf $(BUILD) out

# ---- the pipeline ----------------------------------------------------------------------
# `run` builds first, then runs the pipeline in a sub-make so the stage binaries exist.
run: build
	$(MAKE) --no-print-directory pipeline BUILD=$(BUILD) CONFIG=$(CONFIG) WORLD=$(WORLD) \
	  CAMPAIGN=$(CAMPAIGN) OUT=$(OUT) LIDAR=$(LIDAR) RADIO=$(RADIO) LOG=$(LOG) \
	  LOG_CONFIG=$(LOG_CONFIG) \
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
# RADIO=0 runs odometry + LiDAR SLAM only (scans and odometry, no radio; with LOG= the
# synthesized radio is ignored): the LiDAR loop search is seeded by the ICP chain
# ($(L)/traj_icp.json) instead of the WiFi SLAM trajectory.
LIDAR ?= 1
RADIO ?= 1
ifeq ($(RADIO),0)
  override TECHS :=
  SEED_TRAJ := $(L)/traj_icp.json
  RADIO_LOOPS :=
  ifneq ($(LIDAR),1)
    $(error RADIO=0 needs LIDAR=1: nothing would run)
  endif
else
  SEED_TRAJ := $(R)/traj_wifi.json
  RADIO_LOOPS := $(R)/loops_wifi.json
endif
ifeq ($(LIDAR),1)
  LIDAR_TRAJ := $(L)/traj_lidar.json
  pipeline: configs $(if $(TECHS),radio) lidar $(OUT)/eval/metrics.json
else
  LIDAR_TRAJ :=
  pipeline: configs radio $(OUT)/eval/metrics.json
endif
pipeline:
	@if [ "$(RADIO)" = 0 ]; then echo "pipeline: RADIO=0: no Radio SLAM ran; odometry + LiDAR" \
	  "SLAM (loops seeded by the ICP chain), final trajectory $(L)/traj_lidar.json"; fi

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
  $(R)/radio_map_$(t).json)

$(R)/model_%.json $(R)/model_%.png: $(P)/fingerprints.json $(P)/odometry.json $(C)/train.yaml \
    $(BIN)/rs-train
	$(BIN)/rs-train --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.json \
	  --technology $* --config $(C)/train.yaml --out $(R)/model_$*.json --plot $(R)/model_$*.png

$(R)/loops_%.json: $(P)/fingerprints.json $(P)/odometry.json $(R)/model_%.json \
    $(C)/radio_loops.yaml $(BIN)/rs-radio-loops
	$(BIN)/rs-radio-loops --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.json \
	  --model $(R)/model_$*.json --technology $* --config $(C)/radio_loops.yaml --out $@

$(R)/traj_%.json $(R)/traj_%.tum $(R)/graph_%.g2o: $(P)/odometry.json $(R)/loops_%.json \
    $(C)/optimize.yaml $(BIN)/rs-optimize
	$(BIN)/rs-optimize --odometry $(P)/odometry.json --constraints $(R)/loops_$*.json \
	  --config $(C)/optimize.yaml --out $(R)/traj_$*.json --out-tum $(R)/traj_$*.tum \
	  --out-g2o $(R)/graph_$*.g2o

$(R)/radio_map_%.json $(R)/radio_map_%.csv: $(P)/fingerprints.json $(R)/traj_%.json \
    $(C)/radio_map.yaml $(BIN)/rs-radio-map
	$(BIN)/rs-radio-map --fingerprints $(P)/fingerprints.json --trajectory $(R)/traj_$*.json \
	  --technology $* --config $(C)/radio_map.yaml --out-json $(R)/radio_map_$*.json \
	  --out-csv $(R)/radio_map_$*.csv --plot-dir $(R)/radio_map_$*

# Radio+LiDAR SLAM, seeded by the WiFi SLAM trajectory (RADIO=0: by the ICP chain). The
# radio maps are placed again with the final trajectory (map/radio_map_<tech>.*); the
# WiFi-only maps stay the Radio SLAM output (radio/).
lidar: $(L)/icp.json $(L)/loops_radio_seeded.json $(L)/traj_lidar_pass1.json \
  $(L)/loops_lidar.json $(L)/traj_lidar.json $(M)/map.pgm \
  $(foreach t,$(TECHS),$(M)/radio_map_$(t).json)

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
$(1) &: $(P)/odometry.json $(L)/icp.json $(2) $(RADIO_LOOPS) $(3) \
    $(C)/optimize_lidar.yaml $(BIN)/rs-optimize
	$(BIN)/rs-optimize --section optimize_lidar --odometry $(P)/odometry.json \
	  --constraints $(L)/icp.json --constraints $(strip $(2)) \
	  $(addprefix --constraints ,$(RADIO_LOOPS)) --initial $(strip $(3)) \
	  --config $(C)/optimize_lidar.yaml --out $(firstword $(1)) $(strip $(4))
endef
# RADIO=0: the ICP chain alone (optimize_lidar options), the current estimate that seeds the
# first LiDAR loop search.
$(L)/traj_icp.json: $(P)/odometry.json $(L)/icp.json $(C)/optimize_lidar.yaml $(BIN)/rs-optimize
	$(BIN)/rs-optimize --section optimize_lidar --odometry $(P)/odometry.json \
	  --constraints $(L)/icp.json --config $(C)/optimize_lidar.yaml --out $@

# Pass 1 (the paper's method): loop candidates where the WiFi SLAM trajectory (RADIO=0: the
# ICP chain) says the robot came back; then the first Radio+LiDAR optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_radio_seeded.json,$(SEED_TRAJ)))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar_pass1.json,$(L)/loops_radio_seeded.json,\
  $(SEED_TRAJ),))
# Pass 2: the same search seeded by the pass-1 trajectory, whose metre-level radio errors
# are gone, finds the revisits the radio trajectory placed too far apart; then the final
# optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar.json $(L)/traj_lidar.tum $(L)/graph_lidar.g2o,\
  $(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json,\
  --out-tum $(L)/traj_lidar.tum --out-g2o $(L)/graph_lidar.g2o))

$(M)/map.pgm $(M)/map.yaml &: $(P)/scans.json $(P)/scans.ply $(L)/keyframes.json \
    $(L)/traj_lidar.json $(if $(RADIO_LOOPS),$(R)/traj_wifi.json) $(P)/odometry.json \
    $(C)/rasterize.yaml $(BIN)/rs-rasterize
	$(BIN)/rs-rasterize --scans $(P)/scans.json --points $(P)/scans.ply \
	  --keyframes $(L)/keyframes.json --trajectory $(L)/traj_lidar.json \
	  --compare odometry=$(P)/odometry.json \
	  $(if $(RADIO_LOOPS),--compare radio=$(R)/traj_wifi.json) \
	  $(if $(wildcard $(P)/walls.csv),--walls $(P)/walls.csv) \
	  --config $(C)/rasterize.yaml --out-dir $(M)

# The radio maps placed with the Radio+LiDAR trajectory (when LiDAR ran).
$(M)/radio_map_%.json $(M)/radio_map_%.csv: $(P)/fingerprints.json $(L)/traj_lidar.json \
    $(C)/radio_map.yaml $(BIN)/rs-radio-map
	$(BIN)/rs-radio-map --fingerprints $(P)/fingerprints.json --trajectory $(L)/traj_lidar.json \
	  --technology $* --config $(C)/radio_map.yaml --out-json $(M)/radio_map_$*.json \
	  --out-csv $(M)/radio_map_$*.csv --plot-dir $(M)/radio_map_$*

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
