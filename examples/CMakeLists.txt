# Examples: each one a short tutorial program (see doc/).
