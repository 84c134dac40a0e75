# filled in by the robot work
