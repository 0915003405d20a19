export --format json
