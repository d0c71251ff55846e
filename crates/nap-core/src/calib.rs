//! Laboratory calibration: the 78 coefficients from calibration records (Appendix B Section 3). (in progress)
