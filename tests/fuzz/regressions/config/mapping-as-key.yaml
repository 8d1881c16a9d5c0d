perception:
  {a: 1}: 2
