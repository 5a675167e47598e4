name: partial
outage_partial_fix_probability: 0.4
outage_partial_fix_block_s: 10
outage_partial_fix_dop_factor: 3
