# The paper's filter (SPEC.md's reference paper): the GNSS position error
# taken as white with the receiver's reported std, without the GNSS
# position-error states that `gnss.error_states` turns on by default
# (docs/filters.md, "GNSS position-error states"). The Ceres windows after it
# keep modelling the receiver's error, with node 0's prior shifted by it
# (docs/smoother.md): that was the default until `auto` turned the filter's
# states on without the land-vehicle constraints too.
#
# scripts/compare_paper.sh and scripts/freeway_ekf_seeds.sh pass this file,
# so the twelve-solution tables and the KF-GINS comparison in
# docs/results.md are the paper's design. Use it with
# `bridgenav run|compare --run_config data/config/paper_filter.yaml`.
gnss:
  error_states: false
smoother:
  gnss_error_states: true
