//! Channel files for expfile and nap9: one or more numbers per line, or UDS-1992. (in progress)
