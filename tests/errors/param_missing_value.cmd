check --param Omega
