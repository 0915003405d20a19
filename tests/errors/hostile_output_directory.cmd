export --format json -o tests/errors
