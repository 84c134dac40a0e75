# remote_workcell executable
