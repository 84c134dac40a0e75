# filled in by the lang work
