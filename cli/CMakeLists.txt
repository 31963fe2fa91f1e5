# The nlbt command-line tool.
