//! headsteer: steer a humanoid robot by its head.
