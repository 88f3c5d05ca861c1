# The evaluator: Relative Error and ATE on TUM trajectories (issue 7).
