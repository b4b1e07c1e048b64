# Tests of the satellite plant (issue 3).
