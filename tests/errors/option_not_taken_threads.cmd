pointing --threads 2
