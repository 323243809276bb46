parse:
  format: carmen
  carmen:
    timestamps: auto
    timestamps: log
