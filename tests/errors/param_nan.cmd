check --param Omega=nan
