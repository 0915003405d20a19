modes --param Omega=foo
