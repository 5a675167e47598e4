relative_to_first_epoch: false
outages:
  - {start_s: 1206806480, end_s: 1206806510, label: "#1 tunnel"}
  - {start_s: 1206806590, end_s: 1206806770, label: "#2 skyway"}
  - {start_s: 1206806810, end_s: 1206806870, label: "#3 skyway"}
  - {start_s: 1206806900, end_s: 1206806950, label: "#4 urban canyon"}
  - {start_s: 1206807010, end_s: 1206807040, label: "#5 urban canyon"}
