# Sample programs, one per effect of the paper (they arrive with the beam issues).
