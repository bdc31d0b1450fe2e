"""The PUMA 560 arm: kinematics, joint targets, named poses and the model generator."""
