# link_emulator executable
