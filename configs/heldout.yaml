# The held-out run of `make results` (issue 14 item 9): data/worlds/building-heldout.yaml
# simulated with another seed. Every default was tuned on the small and building worlds at
# seed 1; this world and seed were used for none of them. Every other setting is the default.
# Use: make run WORLD=data/worlds/building-heldout.yaml CONFIG=configs/heldout.yaml
simulate:
  seed: 7
