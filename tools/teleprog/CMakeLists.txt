# teleprog launcher
