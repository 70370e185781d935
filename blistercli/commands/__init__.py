"""The ``blister`` command line: a thin click group. Each command parses its options,
calls the library and writes; errors end in one line and exit code 2."""
