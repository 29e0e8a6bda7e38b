mesh:
  keep_ratio: 0.25  # a comment
candidates:
  num_candidates: 40
render:
  enabled: true
store:
  split_level: snippet
