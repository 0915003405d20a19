export --format m --format json
