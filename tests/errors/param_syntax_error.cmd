check --param Omega=3*
