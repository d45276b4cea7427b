# Example survey ranking file for eq. 5 of Rosenberger et al. (§5.3.1): every participant sorts the weight keys
# by descending importance (first = most important). Made-up answers of 5 participants, for illustration
# only; `evbench benchmark --weights example_survey.yaml` turns them into weights.
rankings:
  - [range, charging, consumption, trunk, head_space, acceleration, slalom, leg_space]
  - [range, consumption, charging, acceleration, slalom, trunk, head_space, leg_space]
  - [charging, range, consumption, head_space, trunk, slalom, acceleration, leg_space]
  - [range, charging, trunk, consumption, acceleration, head_space, leg_space, slalom]
  - [consumption, range, charging, slalom, acceleration, trunk, leg_space, head_space]
