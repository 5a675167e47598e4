outages:
  - {start_s: 120, end_s: 150, label: tunnel}
?  - {start_s: 200, : 120, end_s: 150,end_s: 260}
