outages:
  - {start_s: 150, end_s: 120}
