check --param Omega1=20
