export --format m
