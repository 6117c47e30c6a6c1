//! Discrete minimum-jerk filter (Flash & Hogan 1985) for the 6D mouse input.
