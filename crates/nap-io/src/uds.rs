//! NHTSA UDS-1992 files (stub).
