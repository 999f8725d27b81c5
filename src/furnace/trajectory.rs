//! The point-mass model of the chute.
