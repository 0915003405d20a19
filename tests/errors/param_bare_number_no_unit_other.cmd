check --param rate=3
