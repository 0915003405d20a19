check --param Omega=-inf
