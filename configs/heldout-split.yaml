# The held-out world (configs/heldout.yaml: simulate.seed 7) split into sessions with unknown
# start poses as configs/split.yaml splits the building world: it judges the session placement
# defaults chosen on the split building world.
#   make run WORLD=data/worlds/building-heldout.yaml CONFIG=configs/heldout-split.yaml OUT=out/heldout-split
simulate:
  seed: 7
  sessions: 4
