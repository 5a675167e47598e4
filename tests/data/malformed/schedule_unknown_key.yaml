outages:
  - {start_s: 120, end_s: 150, lable: tunnel}
