input:
  ? [a]
  : 1
