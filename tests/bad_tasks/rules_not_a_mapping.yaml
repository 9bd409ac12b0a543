rules: fast
