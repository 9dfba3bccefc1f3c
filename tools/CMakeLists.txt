# (filled in as the targets land)
