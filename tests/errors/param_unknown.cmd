check --param Omaga=20Hz
