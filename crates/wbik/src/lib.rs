//! Robot model, kinematics and whole-body IK.
