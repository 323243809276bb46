# The sample world's campaign split into sessions with unknown start poses (rs-simulate
# SplitIntoSessions): the simulated multi-session case, to compare with the single-session run.
#   make run WORLD=data/worlds/building.yaml CONFIG=configs/split.yaml OUT=out/building-split
simulate:
  sessions: 4
