check --param Omega=2m
