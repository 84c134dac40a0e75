# link model library (filled in by the link work)
