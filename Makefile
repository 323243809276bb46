# radioslam: build, test, and the make-driven pipeline.
#
#   make run                          simulate the sample world and run both SLAM variants
#   make run WORLD=data/worlds/building.yaml
#   make run CAMPAIGN=/path/to/campaign OUT=out/mine   a recorded campaign (format per CONFIG)
#   make run CAMPAIGN=... LIDAR=0 TECHS=wifi           Radio SLAM only, WiFi only
#   make run CAMPAIGN=... RADIO=0     odometry + LiDAR SLAM only (no radio; also with LOG=);
#                                     a campaign without WiFi and LTE scans runs so by itself
#   make run CAMPAIGNS="dir1 dir2 ..."  several recorded campaigns merged as the sessions of
#                                     one (or CAMPAIGN_LIST=file, one path per line)
#   make run LOG=../shared/datasets/carmen-corrected/intel-corrected.log.gz \
#     LOG_CONFIG=configs/carmen.yaml RADIO_WORLD=data/worlds/carmen-intel-radio.yaml
#                                     a real log with ground truth: rs-parse (LOG_CONFIG) ->
#                                     rs-synthesize (odometry drift + radio of RADIO_WORLD) -> run
#   make report [WORLD=... | CAMPAIGN=... | LOG=...]   run the pipeline, then write
#                                     $(OUT)/report.html (scripts/report.py), one page
#   make test                         build and run every test through ctest
#   make bench                        pose-graph, scan-matching and similarity benchmarks
#                                     -> docs/benchmarks.md
#   make scale [SCALE_REPEATS="1 10 100"] [SCALE_SITES=16] [SCALE_TIMEOUT=600]   simulate,
#                                     parse, train, radio-loops, optimize on the building route
#                                     driven N times and on N buildings side by side: time and
#                                     peak RSS per stage -> docs/scale.md (work in out/scale)
#   make results                      regenerate docs/results.md
#
# Every stage reads only its own config section (extracted by rs-config into
# $(OUT)/config/<section>.yaml, rewritten only when it changes), so editing one section
# re-runs only the stages downstream of it. Outputs are written atomically and
# .DELETE_ON_ERROR removes targets of failed recipes; `make -j` is safe. Each stage ends by
# writing a stamp, $(OUT)/.done/<rule>.d, that lists what it read: a stage killed half-way
# re-runs, and `make -q pipeline` is true only when every stage has finished. The identity of
# CONFIG, WORLD, LOG, LOG_CONFIG, RADIO_WORLD and CAMPAIGN (path, and content hash for the
# small files) is kept in $(OUT)/.identity/, so switching to another, even older, file re-runs
# what depends on it (see scripts/identity.sh).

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
# Several recorded campaigns to merge as sessions (rs-parse --campaign ...), or a file listing
# them (rs-parse --campaign-list); either replaces CAMPAIGN.
CAMPAIGNS ?=
CAMPAIGN_LIST ?=
EMPTY :=
COMMA := ,
ifneq ($(CAMPAIGN_LIST),)
  CAMPAIGN := $(CAMPAIGN_LIST)
else ifneq ($(strip $(CAMPAIGNS)),)
  CAMPAIGN := $(subst $(EMPTY) $(EMPTY),+,$(strip $(foreach c,$(CAMPAIGNS),$(notdir $(abspath $(c))))))
endif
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
# What rs-parse reads: the campaign, the merged campaigns, or the list of them; their identity
# (scripts/identity.sh: the path of each campaign, the content hash of a list file).
ifneq ($(CAMPAIGN_LIST),)
  PARSE_INPUTS := --campaign-list $(CAMPAIGN_LIST)
  CAMPAIGN_IDENTITY := $(CAMPAIGN_LIST)
else ifneq ($(strip $(CAMPAIGNS)),)
  PARSE_INPUTS := $(addprefix --campaign ,$(CAMPAIGNS))
  CAMPAIGN_IDENTITY := $(subst $(EMPTY) $(EMPTY),$(COMMA),$(addprefix @,$(strip $(CAMPAIGNS))))
else
  PARSE_INPUTS := --campaign $(CAMPAIGN_DIR)
  CAMPAIGN_IDENTITY := $(if $(CAMPAIGN),@$(CAMPAIGN))
endif

.PHONY: all deps build test run pipeline radio lidar bench scale results clean format help report
all: build

help:  # The whole header comment, however long it grows.
	@awk 'NR > 1 && !/^#/ { exit } NR > 1 { print }' Makefile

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

SCALE_REPEATS ?= 1 10 100
SCALE_SITES ?= 16
SCALE_TIMEOUT ?= 600
scale: build
	scripts/scale.sh $(BIN) out/scale docs/scale.md "$(SCALE_REPEATS)" $(SCALE_TIMEOUT) \
	  "$(SCALE_SITES)"

format:
	clang-format -i $$(git ls-files '*.h' '*.cc' '*.cpp')

clean:
	rm -rf $(BUILD) out

# ---- the pipeline ----------------------------------------------------------------------
# `run` builds first, then runs the pipeline in a sub-make so the stage binaries exist.
# Without RADIO=, the campaign is parsed first: the pipeline's sub-make reads from the parse
# whether it has radio (see RADIO below).
RUN_VARS = BUILD=$(BUILD) CONFIG=$(CONFIG) WORLD=$(WORLD) CAMPAIGN=$(CAMPAIGN) \
  CAMPAIGNS="$(CAMPAIGNS)" CAMPAIGN_LIST=$(CAMPAIGN_LIST) OUT=$(OUT) LIDAR=$(LIDAR) \
  RADIO=$(RADIO_GIVEN) LOG=$(LOG) LOG_CONFIG=$(LOG_CONFIG) RADIO_WORLD=$(RADIO_WORLD) TECHS="$(TECHS)"
run: build
	$(if $(RADIO_GIVEN),,$(MAKE) --no-print-directory parsed $(RUN_VARS))
	$(MAKE) --no-print-directory pipeline $(RUN_VARS)
	@scripts/summary.sh $(OUT)

results: build
	scripts/make-results.sh $(BUILD)

# ---- report: one self-contained HTML page of a run (scripts/report.py) ----------------
# Stages append their wall time to $(OUT)/timings.tsv for it (outputs carry no time).
export RS_TIMINGS_FILE = $(abspath $(OUT))/timings.tsv
report: run
	python3 scripts/report.py $(OUT)

P := $(OUT)/parsed
R := $(OUT)/radio
L := $(OUT)/lidar
M := $(OUT)/map
C := $(OUT)/config
# Stage stamps (make depfiles written by the stages after their outputs) and input identities.
D := $(OUT)/.done
I := $(OUT)/.identity
# Provenance records paths below OUT relative to it: the same campaign processed into two
# OUT folders gives byte-identical outputs.
export RS_PROVENANCE_ROOT := $(OUT)
# Technologies to run Radio SLAM on (TECHS=wifi for logs without LTE).
TECHS ?= wifi lte

# Removes the temporary files a killed stage may have left beside its outputs $(1): the
# io layer's `.<name>.tmp.XXXXXX` (pipeline/io/atomic_file.h).
CLEAN_TMP = @rm -f $(foreach f,$(1),$(dir $(f)).$(notdir $(f)).tmp.*)

# ---- while the Makefile is read: config sections and input identities -------------------
# Goals that read no OUT; any other goal (pipeline, radio, lidar, a file) runs this block.
NON_PIPELINE_GOALS := all deps build test bench scale results clean format help run report fuzz
ifneq ($(filter-out $(NON_PIPELINE_GOALS),$(MAKECMDGOALS))$(filter run report,$(MAKECMDGOALS)),)
ifneq ($(words $(OUT)),1)
  $(error OUT='$(OUT)': a folder name with spaces is not supported; choose another OUT)
endif
endif
ifneq ($(filter-out $(NON_PIPELINE_GOALS),$(MAKECMDGOALS)),)
ifeq ($(wildcard $(BIN)/rs-config),)
  $(error $(BIN)/rs-config does not exist: run `make build` first, or `make run`)
endif
COMMA := ,
# $(call NOW,command): runs command now (its output to stderr); stops make when it fails.
NOW = $(if $(filter 0,$(lastword $(shell $(1) >&2; echo $$?))),,$(error failed: $(1)))
# One rs-config call writes every section of CONFIG whose content changed (all of CONFIG is
# validated), only when CONFIG's identity changed. The section names come from the registry.
# (No $(wildcard) of $(C) or $(I) before this: make would cache their listings.)
$(call NOW,scripts/identity.sh -c $(C) $(I) config=$(CONFIG) world=$(WORLD) \
  radio_world=$(RADIO_WORLD) log=$(if $(LOG),@$(LOG)$(COMMA))$(LOG_CONFIG) \
  campaign=$(CAMPAIGN_IDENTITY) -- $(BIN)/rs-config --in $(CONFIG) --out-dir $(C))
endif
# A section file that went missing (precious: not an intermediate file to delete).
.PRECIOUS: $(C)/%.yaml
$(C)/%.yaml:
	$(BIN)/rs-config --in $(CONFIG) --out-dir $(C)
# What each stage read, from its stamp. Read with $(file) and $(eval), not `include`: make
# would remake included files that are targets before anything else, even under `make -q`.
$(foreach f,$(wildcard $(D)/*.d),$(eval $(file <$(f))))

# ---- stage rules ------------------------------------------------------------------------
# The pattern of a stage rule (follow it for a new stage):
#   <every output> $(D)/<rule>.d &: <inputs> $(C)/<section>.yaml $(BIN)/rs-<stage>
#   	$(call CLEAN_TMP,<every output>)
#   	$(BIN)/rs-<stage> <flags> --config $(C)/<section>.yaml --depfile $(D)/<rule>.d
# and add $(D)/<rule>.d to the `pipeline` prerequisites. Pattern rules (per technology)
# use $(D)/<rule>_%.d. The stage writes the stamp last; an input the Makefile cannot name
# (files beside a campaign) is still tracked, since the stamp lists every file the stage read.

# LIDAR=0 runs Radio SLAM only (campaigns without a LiDAR, e.g. smartphone traces).
# RADIO=0 runs odometry + LiDAR SLAM only (scans and odometry, no radio; with LOG= the
# synthesized radio is ignored): the LiDAR loop search is seeded by the ICP chain
# ($(L)/traj_icp.json) instead of the WiFi SLAM trajectory, and adds the global
# branch-and-bound search (rs-lidar-loops --radio none: lidar_loops.global_stride_without_radio).
# RADIO unset: read from the parsed campaign ($(P)/campaign.json, which `make run` writes
# first; `make pipeline` reads the parse of an earlier run, if any): a campaign with no WiFi and
# no LTE scans runs as RADIO=0 (say, a ROS bag with only /scan and /odom), and says so.
LIDAR ?= 1
# lidar_loops.chain_seed as the stages will read it (from CONFIG, whose sections $(C) holds
# verbatim): the ICP chain's trajectory is built for the LiDAR loop search with radio only
# when the search uses it (CHAIN_TRAJ below).
ifneq ($(filter-out $(NON_PIPELINE_GOALS),$(MAKECMDGOALS)),)
ifneq ($(LIDAR),0)
CHAIN_SEED := $(shell $(BIN)/rs-config --in $(CONFIG) --get lidar_loops.chain_seed)
ifeq ($(filter true false,$(CHAIN_SEED)),)
  $(error rs-config --in $(CONFIG) --get lidar_loops.chain_seed failed (a build without the \
    LiDAR stages needs LIDAR=0; an older build lacks --get: make build))
endif
endif
endif
RADIO ?=
RADIO_GIVEN := $(RADIO)
ifeq ($(RADIO),)
  RADIO_SCANS := $(shell test -f $(P)/campaign.json && python3 -c 'import json, sys; \
    d = json.load(open(sys.argv[1])); \
    print(sum(d.get(t, {}).get("num_scans", 0) for t in ("wifi", "lte")))' $(P)/campaign.json)
  ifeq ($(RADIO_SCANS),0)
    override RADIO := 0
    RADIO_NOTE := the campaign has no WiFi or LTE scans ($(P)/campaign.json)
  else
    override RADIO := 1
  endif
endif
ifeq ($(RADIO),0)
  override TECHS :=
  SEED_TRAJ := $(L)/traj_icp.json
  RADIO_LOOPS :=
  # Not while `make run` (re)parses: the detection may have read an older parse.
  ifeq ($(LIDAR)$(filter run parsed,$(MAKECMDGOALS)),0)
    $(error RADIO=0$(if $(RADIO_NOTE), ($(RADIO_NOTE))) needs LIDAR=1: nothing would run)
  endif
else
  SEED_TRAJ := $(R)/traj_wifi.json
  RADIO_LOOPS := $(R)/loops_wifi.json
endif
# The second seed of the LiDAR loop search with radio (lidar_loops.chain_seed), else none.
CHAIN_TRAJ := $(if $(RADIO_LOOPS),$(if $(filter true,$(CHAIN_SEED)),$(L)/traj_icp.json))
ifeq ($(LIDAR),1)
  LIDAR_TRAJ := $(L)/traj_lidar.json
  pipeline: $(if $(TECHS),radio) lidar $(D)/evaluate.d
else
  LIDAR_TRAJ :=
  pipeline: radio $(D)/evaluate.d
endif
# Said when the Makefile is read: a recipe on `pipeline` would make `make -q` always false.
ifeq ($(RADIO)$(filter pipeline,$(MAKECMDGOALS)),0pipeline)
  $(info pipeline: RADIO=0$(if $(RADIO_NOTE), ($(RADIO_NOTE))): no Radio SLAM; odometry + \
    LiDAR SLAM (loops seeded by the ICP \
    chain), final trajectory $(L)/traj_lidar.json)
endif
# One rs-config call extracts every section while the Makefile is read (see above).
configs:
.PHONY: configs
# The parse alone (`make run` runs it first when RADIO is unset).
parsed: $(D)/parse.d
.PHONY: parsed

ifneq ($(LOG),)
# The real log, parsed with its own config, then completed by rs-synthesize.
REAL := $(OUT)/real
REAL_FILES := $(addprefix $(REAL)/,odometry.json fingerprints.json scans.json scans.ply \
  campaign.json)
$(REAL_FILES) $(D)/parse_real.d &: $(LOG) $(I)/log $(BIN)/rs-parse
	$(call CLEAN_TMP,$(REAL_FILES) $(REAL)/ground_truth.json)
	$(BIN)/rs-parse --campaign $(LOG) --config $(LOG_CONFIG) --out $(REAL) \
	  --depfile $(D)/parse_real.d
CAMPAIGN_FILES := $(addprefix $(CAMPAIGN_DIR)/,campaign.yaml odometry.csv wifi.csv lte.csv \
  lidar.txt ground_truth.csv synthesized.json)
$(CAMPAIGN_FILES) $(D)/synthesize.d &: $(REAL_FILES) $(I)/radio_world $(C)/synthesize.yaml \
    $(BIN)/rs-synthesize
	$(call CLEAN_TMP,$(CAMPAIGN_FILES))
	$(BIN)/rs-synthesize --parsed-in $(REAL) $(if $(RADIO_WORLD),--radio-world $(RADIO_WORLD)) \
	  --config $(C)/synthesize.yaml --out $(CAMPAIGN_DIR) --depfile $(D)/synthesize.d
CAMPAIGN_FILES += $(D)/synthesize.d
else ifeq ($(CAMPAIGN),)
CAMPAIGN_FILES := $(addprefix $(CAMPAIGN_DIR)/,campaign.yaml odometry.csv wifi.csv lte.csv \
  lidar.txt ground_truth.csv walls.csv)
$(CAMPAIGN_FILES) $(D)/simulate.d &: $(I)/world $(C)/simulate.yaml $(BIN)/rs-simulate
	$(call CLEAN_TMP,$(CAMPAIGN_FILES))
	$(BIN)/rs-simulate --world $(WORLD) --config $(C)/simulate.yaml --out $(CAMPAIGN_DIR) \
	  --depfile $(D)/simulate.d
CAMPAIGN_FILES += $(D)/simulate.d
else
# A recorded campaign: its path is in $(I)/campaign, the files rs-parse read in its stamp.
CAMPAIGN_FILES := $(I)/campaign
endif

PARSED := $(addprefix $(P)/,odometry.json odometry.tum odometry.bin fingerprints.json scans.json \
  scans.ply campaign.json)
$(PARSED) $(D)/parse.d &: $(CAMPAIGN_FILES) $(C)/parse.yaml $(BIN)/rs-parse
	$(call CLEAN_TMP,$(PARSED) $(addprefix $(P)/,ground_truth.json ground_truth.tum walls.csv))
	$(BIN)/rs-parse $(PARSE_INPUTS) --config $(C)/parse.yaml --out $(P) --depfile $(D)/parse.d

# Radio SLAM, once per technology. Every output is named here so that make treats none
# as intermediate: models, loops and config sections are kept, as the debugging surface.
# WiFi and LTE closures in one graph (radio/traj_fused.json) when both technologies run,
# started from the WiFi SLAM trajectory.
FUSED := $(if $(and $(filter wifi,$(TECHS)),$(filter lte,$(TECHS))),$(R)/traj_fused.json)
radio: $(foreach t,$(TECHS),$(D)/train_$(t).d $(D)/radio_loops_$(t).d $(D)/optimize_$(t).d \
  $(D)/radio_map_$(t).d) $(if $(FUSED),$(D)/optimize_fused.d)

$(R)/model_%.json $(R)/model_%.png $(D)/train_%.d: $(P)/fingerprints.json $(P)/odometry.bin \
    $(C)/train.yaml $(BIN)/rs-train
	$(call CLEAN_TMP,$(R)/model_$*.json $(R)/model_$*.png)
	$(BIN)/rs-train --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.bin \
	  --technology $* --config $(C)/train.yaml --out $(R)/model_$*.json --plot $(R)/model_$*.png \
	  --depfile $(D)/train_$*.d

$(R)/loops_%.json $(D)/radio_loops_%.d: $(P)/fingerprints.json $(P)/odometry.bin \
    $(R)/model_%.json $(C)/radio_loops.yaml $(BIN)/rs-radio-loops
	$(call CLEAN_TMP,$(R)/loops_$*.json)
	$(BIN)/rs-radio-loops --fingerprints $(P)/fingerprints.json --odometry $(P)/odometry.bin \
	  --model $(R)/model_$*.json --technology $* --config $(C)/radio_loops.yaml \
	  --out $(R)/loops_$*.json --depfile $(D)/radio_loops_$*.d

OPTIMIZE_FILES = $(addprefix $(R)/,traj_$(1).json traj_$(1).tum graph_$(1).g2o \
  graph_$(1)_optimized.g2o closures_$(1).json)
$(R)/traj_%.json $(R)/traj_%.tum $(R)/graph_%.g2o $(R)/graph_%_optimized.g2o \
    $(R)/closures_%.json $(D)/optimize_%.d: $(P)/odometry.bin $(R)/loops_%.json \
    $(C)/optimize.yaml $(BIN)/rs-optimize
	$(call CLEAN_TMP,$(call OPTIMIZE_FILES,$*))
	$(BIN)/rs-optimize --odometry $(P)/odometry.bin --constraints $(R)/loops_$*.json \
	  --config $(C)/optimize.yaml --out $(R)/traj_$*.json --out-tum $(R)/traj_$*.tum \
	  --out-g2o $(R)/graph_$*.g2o --out-g2o-optimized $(R)/graph_$*_optimized.g2o \
	  --out-closures $(R)/closures_$*.json --depfile $(D)/optimize_$*.d

# The fused WiFi+LTE graph (an explicit rule: it wins over the per-technology pattern): a
# second stage after WiFi SLAM, from its trajectory and its closure decisions
# (closures_wifi.json), with the LTE closures (section optimize_fused, pipeline/graph/optimize.h).
$(call OPTIMIZE_FILES,fused) $(D)/optimize_fused.d &: $(P)/odometry.bin $(R)/closures_wifi.json \
    $(R)/loops_lte.json $(R)/traj_wifi.json $(C)/optimize_fused.yaml $(BIN)/rs-optimize
	$(call CLEAN_TMP,$(call OPTIMIZE_FILES,fused))
	$(BIN)/rs-optimize --section optimize_fused --odometry $(P)/odometry.bin \
	  --constraints $(R)/closures_wifi.json --constraints $(R)/loops_lte.json \
	  --initial $(R)/traj_wifi.json --config $(C)/optimize_fused.yaml \
	  --out $(R)/traj_fused.json --out-tum $(R)/traj_fused.tum --out-g2o $(R)/graph_fused.g2o \
	  --out-g2o-optimized $(R)/graph_fused_optimized.g2o \
	  --out-closures $(R)/closures_fused.json --depfile $(D)/optimize_fused.d

$(R)/radio_map_%.json $(R)/radio_map_%.csv $(D)/radio_map_%.d: $(P)/fingerprints.json \
    $(R)/traj_%.json $(R)/model_%.json $(C)/radio_map.yaml $(BIN)/rs-radio-map
	$(call CLEAN_TMP,$(R)/radio_map_$*.json $(R)/radio_map_$*.csv $(R)/radio_map_$*/*)
	$(BIN)/rs-radio-map --fingerprints $(P)/fingerprints.json --trajectory $(R)/traj_$*.json \
	  --model $(R)/model_$*.json --technology $* --config $(C)/radio_map.yaml \
	  --out-json $(R)/radio_map_$*.json --out-csv $(R)/radio_map_$*.csv \
	  --plot-dir $(R)/radio_map_$* --depfile $(D)/radio_map_$*.d

# Radio+LiDAR SLAM, seeded by the WiFi SLAM trajectory (RADIO=0: by the ICP chain). The
# radio maps are placed again with the final trajectory (map/radio_map_<tech>.*); the
# WiFi-only maps stay the Radio SLAM output (radio/).
lidar: $(D)/lidar_odometry.d $(D)/lidar_loops_radio_seeded.d $(D)/optimize_lidar_pass1.d \
  $(D)/lidar_loops.d $(D)/optimize_lidar.d $(D)/rasterize.d \
  $(foreach t,$(TECHS),$(D)/map_radio_map_$(t).d)

$(L)/icp.json $(L)/keyframes.json $(D)/lidar_odometry.d &: $(P)/scans.json $(P)/scans.ply \
    $(P)/odometry.json $(C)/lidar_odometry.yaml $(BIN)/rs-lidar-odometry
	$(call CLEAN_TMP,$(L)/icp.json $(L)/keyframes.json)
	$(BIN)/rs-lidar-odometry --scans $(P)/scans.json --points $(P)/scans.ply \
	  --odometry $(P)/odometry.json --config $(C)/lidar_odometry.yaml \
	  --out-constraints $(L)/icp.json --out-keyframes $(L)/keyframes.json \
	  --depfile $(D)/lidar_odometry.d

# One LiDAR loop search seeded by a trajectory, and by the ICP chain too when a fourth
# argument is given: $(call LIDAR_LOOPS,output,seed trajectory,stamp[,chain trajectory]).
define LIDAR_LOOPS
$(1) $(3) &: $(P)/scans.json $(P)/scans.ply $(L)/keyframes.json $(2) $(strip $(4)) \
    $(P)/odometry.json \
    $(C)/lidar_loops.yaml $(BIN)/rs-lidar-loops
	$$(call CLEAN_TMP,$(1))
	$(BIN)/rs-lidar-loops --scans $(P)/scans.json --points $(P)/scans.ply \
	  --keyframes $(L)/keyframes.json --trajectory $(2) \
	  $(if $(strip $(4)),--chain-trajectory $(strip $(4))) \
	  --odometry $(P)/odometry.json --config $(C)/lidar_loops.yaml --out $(1) --depfile $(3) \
	  $(if $(RADIO_LOOPS),,--radio none)
endef
# One Radio+LiDAR optimisation of the ICP chain, LiDAR loops and (when optimize_lidar.sources
# lists them) the WiFi constraints:
# $(call OPTIMIZE_LIDAR,outputs,loops,initial,extra args,stamp).
define OPTIMIZE_LIDAR
$(1) $(5) &: $(P)/odometry.json $(L)/icp.json $(2) $(RADIO_LOOPS) $(3) \
    $(C)/optimize_lidar.yaml $(BIN)/rs-optimize
	$$(call CLEAN_TMP,$(1))
	$(BIN)/rs-optimize --section optimize_lidar --odometry $(P)/odometry.json \
	  --constraints $(L)/icp.json --constraints $(strip $(2)) \
	  $(addprefix --constraints ,$(RADIO_LOOPS)) --initial $(strip $(3)) \
	  --config $(C)/optimize_lidar.yaml --out $(firstword $(1)) $(strip $(4)) --depfile $(5)
endef
# The ICP chain alone (optimize_lidar options): RADIO=0, the current estimate that seeds the
# first LiDAR loop search; with radio and lidar_loops.chain_seed, the second seed of both
# searches (--chain-trajectory: candidates around it are joined with the radio-seeded ones);
# with radio and chain_seed off, nothing asks for it and it is not built.
$(L)/traj_icp.json $(D)/optimize_icp.d &: $(P)/odometry.json $(L)/icp.json \
    $(C)/optimize_lidar.yaml $(BIN)/rs-optimize
	$(call CLEAN_TMP,$(L)/traj_icp.json)
	$(BIN)/rs-optimize --section optimize_lidar --odometry $(P)/odometry.json \
	  --constraints $(L)/icp.json --config $(C)/optimize_lidar.yaml --out $(L)/traj_icp.json \
	  --depfile $(D)/optimize_icp.d

# Pass 1 (the paper's method): loop candidates where the WiFi SLAM trajectory (RADIO=0: the
# ICP chain) says the robot came back (with lidar_loops.chain_seed, joined with those around
# the ICP chain); then the first Radio+LiDAR optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_radio_seeded.json,$(SEED_TRAJ),\
  $(D)/lidar_loops_radio_seeded.d,$(CHAIN_TRAJ)))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar_pass1.json,$(L)/loops_radio_seeded.json,\
  $(SEED_TRAJ),,$(D)/optimize_lidar_pass1.d))
# Pass 2: the same search seeded by the pass-1 trajectory, whose metre-level radio errors
# are gone, finds the revisits the radio trajectory placed too far apart; then the final
# optimisation.
$(eval $(call LIDAR_LOOPS,$(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json,$(D)/lidar_loops.d,\
  $(CHAIN_TRAJ)))
$(eval $(call OPTIMIZE_LIDAR,$(L)/traj_lidar.json $(L)/traj_lidar.tum $(L)/graph_lidar.g2o \
  $(L)/graph_lidar_optimized.g2o,$(L)/loops_lidar.json,$(L)/traj_lidar_pass1.json,\
  --out-tum $(L)/traj_lidar.tum --out-g2o $(L)/graph_lidar.g2o \
  --out-g2o-optimized $(L)/graph_lidar_optimized.g2o,$(D)/optimize_lidar.d))

# walls.csv, when the campaign has a floor plan (looked up when the recipe runs).
WALLS_ARG = $$(test -f $(P)/walls.csv && echo --walls $(P)/walls.csv)

MAP_FILES := $(addprefix $(M)/,map.pgm map.yaml map.png map_cloud.ply map_compare.png)
$(MAP_FILES) $(D)/rasterize.d &: $(P)/scans.json $(P)/scans.ply $(L)/keyframes.json \
    $(L)/traj_lidar.json $(if $(RADIO_LOOPS),$(R)/traj_wifi.json) $(P)/odometry.json \
    $(C)/rasterize.yaml $(BIN)/rs-rasterize
	$(call CLEAN_TMP,$(M)/*)
	$(BIN)/rs-rasterize --scans $(P)/scans.json --points $(P)/scans.ply \
	  --keyframes $(L)/keyframes.json --trajectory $(L)/traj_lidar.json \
	  --compare odometry=$(P)/odometry.json \
	  $(if $(RADIO_LOOPS),--compare radio=$(R)/traj_wifi.json) $(WALLS_ARG) \
	  --config $(C)/rasterize.yaml --out-dir $(M) --depfile $(D)/rasterize.d

# The radio maps placed with the Radio+LiDAR trajectory (when LiDAR ran), their heatmaps also
# on the occupancy map's grid (map.yaml: heatmap_<k>_<tech>_on_map.pgm/.yaml).
$(M)/radio_map_%.json $(M)/radio_map_%.csv $(D)/map_radio_map_%.d: $(P)/fingerprints.json \
    $(L)/traj_lidar.json $(R)/model_%.json $(M)/map.yaml $(M)/map.pgm $(C)/radio_map.yaml $(BIN)/rs-radio-map
	$(call CLEAN_TMP,$(M)/radio_map_$*.json $(M)/radio_map_$*.csv $(M)/radio_map_$*/*)
	$(BIN)/rs-radio-map --fingerprints $(P)/fingerprints.json --trajectory $(L)/traj_lidar.json \
	  --model $(R)/model_$*.json --technology $* --config $(C)/radio_map.yaml \
	  --out-json $(M)/radio_map_$*.json --out-csv $(M)/radio_map_$*.csv \
	  --plot-dir $(M)/radio_map_$* --map-grid $(M)/map.yaml \
	  --depfile $(D)/map_radio_map_$*.d

# Evaluation against ground truth. Without ground truth the stamp says so (and old results
# are removed), so that make does not retry it on every run.
EVAL_FILES := $(addprefix $(OUT)/eval/,metrics.json table.md overlay.png sessions.png)
$(EVAL_FILES) $(D)/evaluate.d &: $(P)/campaign.json $(P)/odometry.json \
    $(foreach t,$(TECHS),$(R)/traj_$(t).json) $(FUSED) $(LIDAR_TRAJ) $(C)/evaluate.yaml \
    $(BIN)/rs-evaluate
	$(call CLEAN_TMP,$(EVAL_FILES))
	@if [ ! -f $(P)/ground_truth.json ]; then \
	  echo "evaluate: $(CAMPAIGN_DIR) has no ground truth; skipping"; rm -f $(EVAL_FILES); \
	  mkdir -p $(D); echo "# no ground truth: evaluation skipped" > $(D)/evaluate.d; exit 0; fi; \
	echo $(BIN)/rs-evaluate ...; \
	$(BIN)/rs-evaluate --ground-truth $(P)/ground_truth.json --campaign-summary $(P)/campaign.json \
	  --trajectory odometry=$(P)/odometry.json \
	  $(foreach t,$(TECHS),--trajectory $(t)=$(R)/traj_$(t).json) \
	  $(if $(FUSED),--trajectory fused=$(FUSED)) \
	  $(if $(LIDAR_TRAJ),--trajectory lidar=$(LIDAR_TRAJ)) $(WALLS_ARG) \
	  --config $(C)/evaluate.yaml --out-metrics $(OUT)/eval/metrics.json \
	  --out-table $(OUT)/eval/table.md --out-plot $(OUT)/eval/overlay.png \
	  --out-session-plot $(OUT)/eval/sessions.png --depfile $(D)/evaluate.d

# ---- fuzzing (libFuzzer) -------------------------------------------------------------
# make fuzz [FUZZ_SECONDS=60]: builds the reader fuzz targets (tests/fuzz) with clang, ASan
# and UBSan in $(FUZZ_BUILD) (installing clang and libclang-rt-14-dev first), runs each for
# FUZZ_SECONDS from its committed seeds (tests/fuzz/corpus/<target>) and fails on the first
# crash; crashers land in $(FUZZ_BUILD)/crashes/ (commit them to the corpus as regression
# cases: fuzz_regression_test replays the corpus in every `make test`).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := fuzz_json fuzz_ply fuzz_carmen fuzz_ilc20 fuzz_radio_csv fuzz_yaml
FUZZ_FLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
  -fno-sanitize-recover=undefined
.PHONY: fuzz
fuzz:
	scripts/install-deps.sh --fuzz
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DRADIOSLAM_FUZZ=ON -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)"
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS)
	@mkdir -p $(FUZZ_BUILD)/crashes
	@set -eo pipefail; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t; \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  $(FUZZ_BUILD)/bin/$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -max_len=65536 -print_final_stats=1 -artifact_prefix=$(FUZZ_BUILD)/crashes/$$t- \
	    $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t 2>&1 | tee $(FUZZ_BUILD)/$$t.log \
	    | { grep -E '^(stat::number_of_executed_units|==[0-9]+==|SUMMARY)' || true; }; \
	done
