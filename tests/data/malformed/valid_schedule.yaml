outages:
  - {start_s: 0.5, end_s: 1.5}
