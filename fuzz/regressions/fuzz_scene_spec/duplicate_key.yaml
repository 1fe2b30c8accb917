orchard:
  rows: 2
  rows: 30
