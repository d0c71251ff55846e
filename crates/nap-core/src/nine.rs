//! Nine raw accelerometer channels -> the package's six outputs (A1-17..A1-19, Appendix A3). (in progress)
