check --param Omega=2rpm --param Omega=3Hz
